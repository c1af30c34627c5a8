// The Shading Language preprocessor: libmcpp in standard mode, output and diagnostics in memory.
//
// mcpp options: -N (no non-standard predefined macros such as `unix`, `linux`), -I- (no system
// include folders), -e utf8 (fixed encoding instead of LC_ALL/LANG, which also silences
// "Unknown encoding: C.UTF-8"). Standard mode, not -a: -a pastes tokens across macro edges
// (`-NEG` with NEG = -x gives `--x`) and lets an unterminated " swallow the following lines,
// #endif included. Not -k/-K/-P/-z: no column-keeping, no macro notes in the text, markers kept,
// included files' lines kept.
//
// mcpp's line markers name a file found in its includer's folder by the includer's search-path
// folder plus the name as written (an include "b.h" from /inc/sub/a.h prints /inc/b.h), and it
// searches the folders in $INCLUDE even with -I-. So the markers are rewritten here: the file
// behind each one is found again by mcpp's own search rule and the marker names it absolutely.
#include "common/sl/preprocess.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

extern "C" {
#include <mcpp_lib.h>
}

// mcpp's fopen and fclose, renamed in reyes_core's copy of libmcpp (common/CMakeLists.txt).
// Only called from inside mcpp_lib_main, so under the mcpp mutex.
namespace {
struct McppFiles {
  // A fatal error (an #include nested 256 deep, say) unwinds mcpp with longjmp and leaves the
  // files of its include stack open: run_mcpp closes those left here.
  std::set<FILE*> open;
  // mcpp 2.7.2 crashes (it frees the previous call's include list again) when the main file
  // cannot be opened after an earlier call. If it vanished since preprocess() checked it, mcpp
  // reads an empty file instead.
  std::string main;
  bool main_vanished = false;
} mcpp_files;
}  // namespace

extern "C" FILE* reyes_mcpp_fopen(const char* path, const char* mode) {
  FILE* f = std::fopen(path, mode);
  if (!f && path == mcpp_files.main) {
    f = std::fopen("/dev/null", mode);
    mcpp_files.main_vanished = true;
  }
  if (f) mcpp_files.open.insert(f);
  return f;
}

extern "C" int reyes_mcpp_fclose(FILE* f) {
  mcpp_files.open.erase(f);
  return std::fclose(f);
}

#if defined(__SANITIZE_ADDRESS__)
#define REYES_MCPP_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define REYES_MCPP_UNDER_ASAN 1
#endif
#endif
#ifdef REYES_MCPP_UNDER_ASAN
// For LeakSanitizer: mcpp 2.7.2 keeps a few small allocations of every call, and after a fatal
// error the include stack it unwound (about 350 bytes a level). Its own, allocated by its xmalloc.
extern "C" const char* __lsan_default_suppressions() { return "leak:xmalloc\n"; }
#endif

namespace reyes::sl {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Paths

// Absolute, with symbolic links and ".." resolved where the file exists.
std::string absolute_path(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  fs::path c = fs::weakly_canonical(a, ec);
  return (ec ? a.lexically_normal() : c).string();
}

// A folder as mcpp prefixes it to a header name: absolute, with a trailing '/'.
std::string dir_prefix(const fs::path& dir) {
  std::string s = absolute_path(dir);
  return s.ends_with('/') ? s : s + '/';
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

struct SearchPath {
  std::string main;                     // the .sl file, absolute
  std::vector<std::string> shown_dirs;  // include_dirs, absolute, for messages
  std::vector<std::string> dirs;        // the existing ones as given to mcpp, with trailing '/'
  std::vector<std::string> env_dirs;    // $INCLUDE's folders: mcpp reads them after dirs
};

std::vector<std::string> include_env_dirs() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("INCLUDE");
  std::stringstream ss(env ? env : "");
  for (std::string d; std::getline(ss, d, ':');)
    if (!d.empty() && is_dir(d)) dirs.push_back(dir_prefix(d));
  return dirs;
}

SearchPath make_search_path(const PreprocessInput& in) {
  SearchPath sp;
  sp.main = absolute_path(in.path);
  for (const auto& d : in.include_dirs) {
    sp.shown_dirs.push_back(absolute_path(d));
    if (is_dir(d)) sp.dirs.push_back(dir_prefix(d));
  }
  sp.env_dirs = include_env_dirs();
  return sp;
}

// ---------------------------------------------------------------------------------------------
// mcpp

std::vector<std::string> mcpp_args(const PreprocessInput& in, const SearchPath& sp) {
  std::vector<std::string> args = {"mcpp", "-N", "-I-", "-e", "utf8"};
  bool reyes_given = false;
  for (const auto& [name, value] : in.defines) {
    args.insert(args.end(), {"-D", name + "=" + value});
    reyes_given = reyes_given || name == "__REYES__";
  }
  if (!reyes_given) args.insert(args.end(), {"-D", "__REYES__=1"});
  for (const auto& d : sp.dirs) args.insert(args.end(), {"-I", d});
  args.push_back(sp.main);
  return args;
}

struct McppOutput {
  int status = 0;
  bool main_vanished = false;
  std::string out, err;
};

std::string take_buffer(OUTDEST which) {
  const char* s = mcpp_get_mem_buffer(which);
  return s ? s : "";
}

McppOutput run_mcpp(std::vector<std::string> args) {
  // libmcpp is a non-reentrant C library: its options, macro table, include stack and output
  // buffers are globals. One call at a time in the whole process.
  static std::mutex mcpp_mutex;
  std::lock_guard lock(mcpp_mutex);
  mcpp_files = {{}, args.back(), false};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  mcpp_reset_def_out_func();  // mcpp's own output functions, which honour the memory buffers
  mcpp_use_mem_buffers(1);    // empties the buffers; nothing reaches stdout or stderr
  McppOutput r;
  r.status = mcpp_lib_main(static_cast<int>(args.size()), argv.data());  // resets its globals
  r.out = take_buffer(OUT);
  r.err = take_buffer(ERR);
  // Frees the buffers. Never mcpp_use_mem_buffers(0): 2.7.2 then frees them without forgetting
  // them, and the next call frees them again.
  mcpp_use_mem_buffers(1);
  for (FILE* f : mcpp_files.open) std::fclose(f);  // left open by a fatal error
  r.main_vanished = mcpp_files.main_vanished;
  mcpp_files = {};
  return r;
}

// mcpp 2.7.2 also crashes on a bad -D after an earlier call, so the names are checked here.
bool check_defines(const PreprocessInput& in, PreprocessResult& r) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  for (const auto& [name, value] : in.defines) {
    if (!std::regex_match(name, identifier) || name == "defined")
      r.errors.push_back("<defines>:0: -D " + name + ": the macro name is not an identifier");
    else if (value.find_first_of("\r\n") != std::string::npos)
      r.errors.push_back("<defines>:0: -D " + name + ": the value has a line break");
  }
  return r.errors.empty();
}

// ---------------------------------------------------------------------------------------------
// Diagnostics: "    /abs/file.sl:12: error: message", then the source line, then "    from ..."

struct Diagnostic {
  std::string file, severity, message, source_line;
  long line = 0;
};

bool is_angle_include(const std::string& source_line) {
  size_t i = source_line.find("include");
  if (i == std::string::npos) return false;
  i = source_line.find_first_not_of(" \t", i + 7);
  return i != std::string::npos && source_line[i] == '<';
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// The folders mcpp searched for a missing header, in its order.
std::string searched_folders(const Diagnostic& d, const SearchPath& sp) {
  std::vector<std::string> dirs;
  if (!is_angle_include(d.source_line)) dirs.push_back(fs::path(d.file).parent_path().string());
  dirs.insert(dirs.end(), sp.shown_dirs.begin(), sp.shown_dirs.end());
  for (const auto& e : sp.env_dirs)
    dirs.push_back(fs::path(e).parent_path().string() + " ($INCLUDE)");
  return " (searched: " + (dirs.empty() ? "no folder" : join(dirs, ", ")) + ")";
}

std::string format(const Diagnostic& d, const SearchPath& sp) {
  std::string msg = d.message;
  if (msg.starts_with("Can't open include file")) msg += searched_folders(d, sp);
  return absolute_path(d.file) + ":" + std::to_string(d.line) + ": " + msg;
}

// Adds mcpp's diagnostics to the result; returns the lines that name no file and line.
std::vector<std::string> add_diagnostics(const std::string& err, const SearchPath& sp,
                                         PreprocessResult& r) {
  static const std::regex located(R"(^\s*(.+?):(\d{1,15}): (fatal error|error|warning): (.*)$)");
  static const std::regex summary(R"(^\d+ errors? in preprocessor\.$)");
  std::vector<Diagnostic> diags;
  std::vector<std::string> loose;
  std::stringstream ss(err);
  for (std::string l; std::getline(ss, l);) {
    std::smatch m;
    if (std::regex_match(l, m, located)) {
      diags.push_back({m[1], m[3], m[4], "", std::stol(m[2])});
    } else if (!diags.empty() && l.starts_with("    ") && !l.starts_with("    from ")) {
      if (diags.back().source_line.empty()) diags.back().source_line = l;
    } else if (diags.empty() && !l.empty() && !std::regex_match(l, summary)) {
      loose.push_back(l);
    }
  }
  for (const auto& d : diags)
    (d.severity == "warning" ? r.warnings : r.errors).push_back(format(d, sp));
  return loose;
}

// ---------------------------------------------------------------------------------------------
// Line markers

struct Marker {
  long line = 0;
  std::string file;  // empty: the current file
};

std::optional<Marker> parse_marker(const std::string& l) {
  static const std::regex marker(R"re(^#(?:line)?[ \t]+(\d{1,15})(?:[ \t]+"(.*)")?[ \t\d]*$)re");
  std::smatch m;
  if (!std::regex_match(l, m, marker)) return std::nullopt;
  return Marker{std::stol(m[1]), m[2]};
}

// Line `n` (1-based) of a file, or "".
std::string read_line(const fs::path& file, long n) {
  std::ifstream f(file);
  std::string l;
  for (long i = 0; i < n && std::getline(f, l); ++i) {
  }
  return l;
}

// Rewrites mcpp's markers to `#line N "/absolute/file"` and lists the files entered.
class MarkerRewriter {
 public:
  MarkerRewriter(const SearchPath& sp, PreprocessResult& r) : sp_(sp), r_(r) {}

  void feed(const std::string& l) {
    if (auto m = parse_marker(l)) return on_marker(*m);
    r_.text += l + '\n';
    if (!stack_.empty()) ++stack_.back().next_line;
  }

 private:
  struct Frame {
    std::string printed;  // the name mcpp gives it
    fs::path real;        // the file read
    std::string dirp;     // the search-path folder mcpp found it (or its includer) in; "" for none
    std::string shown;    // the name written in our markers
    long next_line = 1;   // the line of this file the next text line comes from
  };
  struct Candidate {
    fs::path path;
    std::string dirp;
    bool local = false;  // found in the includer's folder
    bool env = false;    // found in a folder of $INCLUDE
  };

  // mcpp marks line 1 of every file it enters (a return is never to line 1: it is to the line
  // after an #include), a return by the includer's name, and a #line directive by its name.
  void on_marker(const Marker& m) {
    if (stack_.empty()) {
      push({m.file, sp_.main, "", sp_.main});
    } else if (!m.file.empty() && !(m.line == 1 && enter(m.file)) && m.file != top().printed &&
               !pop_to(m.file)) {
      rename(m.file);
    }
    top().next_line = m.line;
    // The name is not escaped (as mcpp's are not): the lexer takes what is between the quotes.
    r_.text += "#line " + std::to_string(m.line) + " \"" + top().shown + "\"\n";
  }

  Frame& top() { return stack_.back(); }

  void push(Frame f) {
    std::string path = f.real.string();
    if (std::find(r_.included_files.begin(), r_.included_files.end(), path) ==
        r_.included_files.end())
      r_.included_files.push_back(path);
    stack_.push_back(std::move(f));
  }

  // A return to an including file (possibly several levels up at once).
  bool pop_to(const std::string& printed) {
    for (size_t i = stack_.size() - 1; i-- > 0;) {
      if (stack_[i].printed != printed) continue;
      stack_.resize(i + 1);
      return true;
    }
    return false;
  }

  // A #line directive in the source: its name is kept as written.
  void rename(const std::string& name) { top().printed = top().shown = name; }

  bool enter(const std::string& printed) {
    auto c = resolve(printed);
    if (!c) return false;
    if (c->env && !c->local) report_env_include(*c);
    push({printed, absolute_path(c->path), c->dirp, absolute_path(c->path)});
    return true;
  }

  void report_env_include(const Candidate& c) {
    r_.errors.push_back(top().shown + ":" + std::to_string(top().next_line) + ": " +
                        c.path.string() +
                        " was found only through the INCLUDE environment variable, which is "
                        "not on the shader search path");
  }

  // The file mcpp opened for a marker naming a new file: the name is the folder mcpp found the
  // file (or, for a file in its includer's folder, the includer) in, plus the name as written.
  std::optional<Candidate> resolve(const std::string& printed) {
    std::vector<Candidate> cands;
    for (const auto& d : sp_.dirs) add_candidates(printed, d, false, cands);
    for (const auto& d : sp_.env_dirs) add_candidates(printed, d, true, cands);
    if (fs::path(printed).is_absolute())
      cands.push_back({printed, "", false, false});
    else if (top().dirp.empty())
      cands.push_back({top().real.parent_path() / printed, "", true, false});
    std::erase_if(cands, [](const Candidate& c) { return !is_file(c.path); });
    if (cands.empty()) return std::nullopt;
    return pick(cands, distinct(cands) == 1 || !includer_uses_angle());
  }

  void add_candidates(const std::string& printed, const std::string& dir, bool env,
                      std::vector<Candidate>& cands) {
    if (!printed.starts_with(dir)) return;
    std::string rest = printed.substr(dir.size());
    if (top().dirp == dir) cands.push_back({top().real.parent_path() / rest, dir, true, env});
    cands.push_back({fs::path(dir) / rest, dir, false, env});
  }

  static size_t distinct(const std::vector<Candidate>& cands) {
    std::vector<std::string> paths;
    for (const auto& c : cands) paths.push_back(absolute_path(c.path));
    std::sort(paths.begin(), paths.end());
    return std::unique(paths.begin(), paths.end()) - paths.begin();
  }

  // mcpp's order: #include "x" tries the includer's folder first, #include <x> never does.
  static Candidate pick(const std::vector<Candidate>& cands, bool quoted_form) {
    for (const auto& c : cands)
      if (c.local == quoted_form) return c;
    return cands.front();
  }

  // Only asked when the candidates differ: the includer's #include line is on next_line.
  bool includer_uses_angle() {
    return is_angle_include(read_line(top().real, top().next_line));
  }

  const SearchPath& sp_;
  PreprocessResult& r_;
  std::vector<Frame> stack_;
};

void rewrite_markers(const std::string& out, const SearchPath& sp, PreprocessResult& r) {
  MarkerRewriter rewriter(sp, r);
  std::stringstream ss(out);
  for (std::string l; std::getline(ss, l);) rewriter.feed(l);
}

}  // namespace

PreprocessResult preprocess(const PreprocessInput& in) {
  PreprocessResult r;
  SearchPath sp = make_search_path(in);
  if (!is_file(sp.main)) r.errors.push_back(sp.main + ":0: cannot read the shader source file");
  if (!r.errors.empty() || !check_defines(in, r)) return r;
  McppOutput out = run_mcpp(mcpp_args(in, sp));
  if (out.main_vanished) r.errors.push_back(sp.main + ":0: the shader source file vanished");
  rewrite_markers(out.out, sp, r);
  std::vector<std::string> loose = add_diagnostics(out.err, sp, r);
  if (loose.size() > 2) loose.resize(2);
  if (out.status != 0 && r.errors.empty()) {
    std::string why = loose.empty() ? "status " + std::to_string(out.status) : join(loose, "; ");
    r.errors.push_back(sp.main + ":0: mcpp failed: " + why);
  }
  r.ok = out.status == 0 && r.errors.empty();
  return r;
}

}  // namespace reyes::sl
