// The Shading Language preprocessor (libmcpp): macros, conditionals, includes and their line
// markers, diagnostics, repeated and failing calls, and the public shader corpus.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "common/sl/preprocess.h"

namespace reyes::sl {
namespace {

namespace fs = std::filesystem;

const char* const kCorpus = "/work/shared/shaders";

struct TempDir {
  fs::path p;
  TempDir() {
    p = fs::temp_directory_path() / ("reyes_sl_preprocess_test_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    p = fs::canonical(p);
  }
  ~TempDir() { fs::remove_all(p); }
  std::string write(const std::string& rel, const std::string& text) const {
    fs::create_directories((p / rel).parent_path());
    std::ofstream(p / rel) << text;
    return (p / rel).string();
  }
  std::string dir(const std::string& rel) const { return (p / rel).string(); }
};

// Where an output line came from, found through the #line markers.
struct Loc {
  std::string file;
  int line = 0;
  bool operator==(const Loc&) const = default;
};
std::ostream& operator<<(std::ostream& os, const Loc& l) { return os << l.file << ":" << l.line; }

struct MappedLine {
  Loc loc;
  std::string text;
};

// Maps every text line through the markers: `#line N "f"` says the next line is line N of f.
std::vector<MappedLine> map_lines(const std::string& text) {
  static const std::regex marker(R"re(^#line (\d+) "(.*)"$)re");
  std::vector<MappedLine> out;
  Loc cur;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) {
    std::smatch m;
    if (std::regex_match(l, m, marker)) {
      cur = {m[2], std::stoi(m[1])};
      continue;
    }
    out.push_back({cur, l});
    ++cur.line;
  }
  return out;
}

// The location of the (only) line holding `token`.
Loc where(const std::string& text, const std::string& token) {
  std::vector<Loc> found;
  for (const auto& ml : map_lines(text))
    if (std::regex_search(ml.text, std::regex("\\b" + token + "\\b"))) found.push_back(ml.loc);
  EXPECT_EQ(found.size(), 1u) << token << " in\n" << text;
  return found.empty() ? Loc{} : found[0];
}

// The text without markers, runs of white space made one space.
std::string flat(const std::string& text) {
  std::string s;
  for (const auto& ml : map_lines(text)) s += ml.text + " ";
  s = std::regex_replace(s, std::regex("\\s+"), " ");
  return s;
}

// The text without markers or white space.
std::string squeezed(const std::string& text) {
  std::string s;
  for (const auto& ml : map_lines(text)) s += ml.text;
  std::erase_if(s, [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
  return s;
}

int open_fds() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string first_error(const PreprocessResult& r) {
  return r.errors.empty() ? "(no error)" : r.errors.front();
}

PreprocessResult run(const std::string& path, std::vector<std::string> dirs = {},
                     std::vector<std::pair<std::string, std::string>> defines = {}) {
  return preprocess({path, std::move(dirs), std::move(defines)});
}

TEST(SlPreprocess, ObjectAndFunctionLikeDefines) {
  TempDir t;
  std::string sl = t.write("m.sl",
                           "#define KD 0.25\n"
                           "#define SQ(x) ((x)*(x))\n"
                           "#define MIX(a, b, t) ((a) * (1 - (t)) + (b) * (t))\n"
                           "surface m() {\n"
                           "  float k = SQ(KD);\n"
                           "  float q = MIX(KD, QUALITY, 0.5);\n"
                           "  float r = __REYES__;\n"
                           "}\n");
  PreprocessResult r = run(sl, {}, {{"QUALITY", "3"}});
  ASSERT_TRUE(r.ok) << first_error(r);
  std::string f = squeezed(r.text);
  EXPECT_TRUE(contains(f, "floatk=((0.25)*(0.25));")) << f;
  EXPECT_TRUE(contains(f, "floatq=((0.25)*(1-(0.5))+(3)*(0.5));")) << f;
  EXPECT_TRUE(contains(f, "floatr=1;")) << f;
  EXPECT_FALSE(contains(f, "define")) << f;
  EXPECT_EQ(where(r.text, "k"), (Loc{sl, 5}));
  EXPECT_EQ(where(r.text, "r"), (Loc{sl, 7}));
  EXPECT_TRUE(r.errors.empty());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.included_files, std::vector<std::string>{sl});
}

TEST(SlPreprocess, Conditionals) {
  TempDir t;
  std::string sl = t.write("c.sl",
                           "#define A 2\n"
                           "#if A > 1\n"
                           "float if_taken;\n"
                           "#else\n"
                           "float if_skipped;\n"
                           "#endif\n"
                           "#ifdef B\n"
                           "float ifdef_skipped;\n"
                           "#elif defined(A) && !defined(C)\n"
                           "float elif_taken;\n"
                           "#endif\n"
                           "#ifndef FROM_CALLER\n"
                           "float ifndef_skipped;\n"
                           "#else\n"
                           "float else_taken;\n"
                           "#endif\n"
                           "#if 0\n"
                           "float zero_skipped;\n"
                           "#endif\n");
  PreprocessResult r = run(sl, {}, {{"FROM_CALLER", ""}});
  ASSERT_TRUE(r.ok) << first_error(r);
  for (const char* gone : {"if_skipped", "ifdef_skipped", "ifndef_skipped", "zero_skipped"})
    EXPECT_FALSE(contains(r.text, gone)) << gone;
  EXPECT_EQ(where(r.text, "if_taken"), (Loc{sl, 3}));
  EXPECT_EQ(where(r.text, "elif_taken"), (Loc{sl, 10}));
  EXPECT_EQ(where(r.text, "else_taken"), (Loc{sl, 15}));
}

TEST(SlPreprocess, CommentsApostrophesAndRslOperators) {
  TempDir t;
  std::string sl = t.write("o.sl",
                           "/* it's the shader's comment,\n"
                           "   don't mind it */\n"
                           "surface o() { // Ward's model isn't used\n"
                           "  float d = N . I; /* a dot product */ vector c = A ^ B;\n"
                           "  printf(\"it's %f\\n\", d);\n"
                           "}\n");
  PreprocessResult r = run(sl);
  ASSERT_TRUE(r.ok) << first_error(r);
  EXPECT_TRUE(r.warnings.empty());
  std::string f = flat(r.text);
  EXPECT_FALSE(contains(f, "Ward")) << f;
  EXPECT_FALSE(contains(f, "comment")) << f;
  EXPECT_TRUE(contains(f, "float d = N . I; vector c = A ^ B;")) << f;
  EXPECT_TRUE(contains(f, "printf(\"it's %f\\n\", d);")) << f;
  EXPECT_EQ(where(r.text, "surface"), (Loc{sl, 3}));
  EXPECT_EQ(where(r.text, "printf"), (Loc{sl, 5}));
}

// mcpp's standard mode reads skipped groups as tokens: a lone apostrophe there is an error
// (GCC only warns). Its -a mode would accept it but breaks macro expansion, so it is not used.
TEST(SlPreprocess, LoneApostropheInSkippedGroupIsReported) {
  TempDir t;
  std::string sl = t.write("q.sl", "#if 0\nit's not compiled\n#endif\nfloat x;\n");
  PreprocessResult r = run(sl);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_TRUE(r.errors[0].starts_with(sl + ":2: Unterminated character constant")) << r.errors[0];
}

TEST(SlPreprocess, IncludeFromOwnFolderFirstThenIncludeDirsInOrder) {
  TempDir t;
  std::string sl = t.write("src/s.sl",
                           "#include \"own.h\"\n"
                           "#include \"both.h\"\n"
                           "#include \"first.h\"\n"
                           "#include <angle.h>\n"
                           "float s5;\n");
  std::string own = t.write("src/own.h", "float own_h;\n");
  std::string both = t.write("src/both.h", "float both_own;\n");
  t.write("inc1/both.h", "float both_inc1;\n");
  std::string first = t.write("inc1/first.h", "float first_inc1;\n");
  t.write("inc2/first.h", "float first_inc2;\n");
  t.write("src/angle.h", "float angle_own;\n");
  std::string angle = t.write("inc2/angle.h", "float angle_inc2;\n");
  PreprocessResult r = run(sl, {t.dir("inc1"), t.dir("inc2")});
  ASSERT_TRUE(r.ok) << first_error(r);
  EXPECT_EQ(where(r.text, "own_h"), (Loc{own, 1}));
  EXPECT_EQ(where(r.text, "both_own"), (Loc{both, 1}));
  EXPECT_EQ(where(r.text, "first_inc1"), (Loc{first, 1}));
  EXPECT_EQ(where(r.text, "angle_inc2"), (Loc{angle, 1}));
  EXPECT_EQ(where(r.text, "s5"), (Loc{sl, 5}));
  for (const char* gone : {"both_inc1", "first_inc2", "angle_own"})
    EXPECT_FALSE(contains(r.text, gone)) << gone;
  EXPECT_EQ(r.included_files, (std::vector<std::string>{sl, own, both, first, angle}));
}

// mcpp itself names b.h below "<inc>/b.h" (the includer's search folder plus the name as
// written); the markers must name the file really read, <inc>/lib/b.h.
TEST(SlPreprocess, NestedIncludesKeepExactLineMarkers) {
  TempDir t;
  std::string sl = t.write("shader/n.sl",
                           "// main\n"
                           "float main2;\n"
                           "#include <lib/a.h>\n"
                           "float main4;\n"
                           "#include \"local/c.h\"\n"
                           "\n"
                           "float main7;\n");
  std::string a = t.write("inc/lib/a.h",
                          "#ifndef A_H\n#define A_H\n"
                          "float a3;\n"
                          "#include \"b.h\"\n"
                          "float a5;\n"
                          "#endif\n");
  std::string b = t.write("inc/lib/b.h",
                          "/* b.h:\n   a comment\n   of lines */\n"
                          "#define B_VALUE 7\n"
                          "\n"
                          "#include \"a.h\"\n"
                          "float b7 = B_VALUE;\n");
  t.write("inc/b.h", "float wrong_b;\n");  // where mcpp's own marker points
  std::string c = t.write("shader/local/c.h", "\n\n#include \"d.h\"\nfloat c4;\n");
  std::string d = t.write("shader/local/d.h", std::string(20, '\n') + "float d21;\n");
  PreprocessResult r = run(sl, {t.dir("inc")});
  ASSERT_TRUE(r.ok) << first_error(r);
  EXPECT_EQ(where(r.text, "main2"), (Loc{sl, 2}));
  EXPECT_EQ(where(r.text, "a3"), (Loc{a, 3}));
  EXPECT_EQ(where(r.text, "b7"), (Loc{b, 7}));
  EXPECT_EQ(where(r.text, "a5"), (Loc{a, 5}));
  EXPECT_EQ(where(r.text, "main4"), (Loc{sl, 4}));
  EXPECT_EQ(where(r.text, "d21"), (Loc{d, 21}));
  EXPECT_EQ(where(r.text, "c4"), (Loc{c, 4}));
  EXPECT_EQ(where(r.text, "main7"), (Loc{sl, 7}));
  EXPECT_FALSE(contains(r.text, "wrong_b"));
  EXPECT_EQ(r.included_files, (std::vector<std::string>{sl, a, b, c, d}));
  // Every marker names a file read; every included file is entered at line 1.
  static const std::regex marker(R"re(^#line (\d+) "(.*)"$)re");
  std::set<std::string> entered;
  std::stringstream ss(r.text);
  for (std::string l; std::getline(ss, l);) {
    std::smatch m;
    if (!l.starts_with("#")) continue;
    ASSERT_TRUE(std::regex_match(l, m, marker)) << l;
    EXPECT_NE(std::find(r.included_files.begin(), r.included_files.end(), m[2]),
              r.included_files.end()) << l;
    if (m[1] == "1") entered.insert(m[2]);
  }
  EXPECT_EQ(entered, (std::set<std::string>{sl, a, b, c, d}));
}

TEST(SlPreprocess, MissingIncludeNamesFileLineAndSearchedFolders) {
  TempDir t;
  std::string sl = t.write("src/m.sl", "float x;\n\n#include \"nothere.h\"\nfloat y;\n");
  PreprocessResult r = run(sl, {t.dir("inc"), t.dir("more")});
  fs::create_directories(t.p / "inc");
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], sl + ":3: Can't open include file \"nothere.h\" (searched: " +
                             t.dir("src") + ", " + t.dir("inc") + ", " + t.dir("more") + ")");
  EXPECT_EQ(r.included_files, std::vector<std::string>{sl});
}

TEST(SlPreprocess, MissingIncludeInAHeaderNamesTheHeader) {
  TempDir t;
  std::string sl = t.write("src/m.sl", "#include <h.h>\n");
  std::string h = t.write("inc/h.h", "float h1;\n#include <gone.h>\n");
  PreprocessResult r = run(sl, {t.dir("inc")});
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0],
            h + ":2: Can't open include file \"gone.h\" (searched: " + t.dir("inc") + ")");
}

TEST(SlPreprocess, ErrorDirectiveAndMissingSourceFile) {
  TempDir t;
  std::string sl = t.write("e.sl", "float x;\n#error no such feature\n");
  PreprocessResult r = run(sl);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_TRUE(r.errors[0].starts_with(sl + ":2: #error no such feature")) << r.errors[0];
  PreprocessResult none = run(t.dir("none.sl"));
  EXPECT_FALSE(none.ok);
  ASSERT_EQ(none.errors.size(), 1u);
  EXPECT_TRUE(none.errors[0].starts_with(t.dir("none.sl") + ":")) << none.errors[0];
}

TEST(SlPreprocess, LineDirectiveInSourceIsKept) {
  TempDir t;
  std::string sl = t.write("l.sl", "float a;\n#line 100 \"generated.sl\"\nfloat g100;\n");
  PreprocessResult r = run(sl);
  ASSERT_TRUE(r.ok) << first_error(r);
  EXPECT_EQ(where(r.text, "a"), (Loc{sl, 1}));
  EXPECT_EQ(where(r.text, "g100"), (Loc{"generated.sl", 100}));
  EXPECT_EQ(r.included_files, std::vector<std::string>{sl});
}

TEST(SlPreprocess, TwoCallsInARowShareNoState) {
  TempDir t;
  std::string one = t.write("one.sl", "#define FROM_ONE 1\n#pragma once\nfloat one;\n");
  std::string two = t.write("two.sl", "#ifdef FROM_ONE\nfloat leaked;\n#endif\nfloat two;\n");
  PreprocessResult r1 = run(one, {}, {{"CALLER", "1"}});
  PreprocessResult r2 = run(two);
  PreprocessResult r1again = run(one, {}, {{"CALLER", "1"}});
  ASSERT_TRUE(r1.ok && r2.ok && r1again.ok);
  EXPECT_EQ(r1.text, r1again.text);
  EXPECT_EQ(r1.included_files, r1again.included_files);
  EXPECT_FALSE(contains(r2.text, "leaked"));
  EXPECT_EQ(where(r2.text, "two"), (Loc{two, 4}));
  EXPECT_EQ(r2.included_files, std::vector<std::string>{two});
}

TEST(SlPreprocess, CallAfterFailingCallsWorks) {
  TempDir t;
  std::string good = t.write("good.sl", "#include \"g.h\"\nfloat good2 = G;\n");
  std::string gh = t.write("g.h", "#define G 4\n");
  std::string bad = t.write("bad.sl", "#include \"g.h\"\n#if\nfloat bad;\n");
  std::string loop = t.write("loop.sl", "#include \"loop.sl\"\n");  // fatal: nested 256 deep
  std::vector<std::function<PreprocessResult()>> failing = {
      [&] { return run(bad); },
      [&] { return run(loop); },
      [&] { return run(good, {}, {{"F(a", "1"}}); },  // would crash mcpp if passed on
      [&] { return run(t.dir("gone.sl")); },
      [&] { return run(loop); },
  };
  PreprocessResult before = run(good);
  int fds = open_fds();
  for (size_t i = 0; i < failing.size(); ++i) {
    PreprocessResult f = failing[i]();
    EXPECT_FALSE(f.ok) << i;
    EXPECT_FALSE(f.errors.empty()) << i;
    EXPECT_EQ(open_fds(), fds) << i << ": mcpp left files open";
    PreprocessResult after = run(good);
    ASSERT_TRUE(after.ok) << i << ": " << first_error(after);
    EXPECT_TRUE(after.errors.empty());
    EXPECT_TRUE(after.warnings.empty());
    EXPECT_EQ(after.text, before.text);
    EXPECT_EQ(after.included_files, (std::vector<std::string>{good, gh}));
  }
  EXPECT_TRUE(contains(squeezed(before.text), "floatgood2=4;"));
  EXPECT_TRUE(contains(run(loop).errors.at(0), "More than 256 nesting of #include"));
}

TEST(SlPreprocess, BadDefinesAreRefused) {
  TempDir t;
  std::string sl = t.write("d.sl", "float d = X;\n");
  for (const std::string name : {"F(a", "F(a)", "1X", "", "defined", "X Y"}) {
    PreprocessResult r = run(sl, {}, {{name, "1"}});
    EXPECT_FALSE(r.ok) << name;
    ASSERT_EQ(r.errors.size(), 1u) << name;
    EXPECT_TRUE(contains(r.errors[0], "not an identifier")) << r.errors[0];
  }
  PreprocessResult nl = run(sl, {}, {{"X", "1\n2"}});
  EXPECT_FALSE(nl.ok);
  PreprocessResult good = run(sl, {}, {{"X", "-I/etc"}});
  ASSERT_TRUE(good.ok) << first_error(good);
  EXPECT_TRUE(contains(squeezed(good.text), "floatd=-I/etc;")) << good.text;
}

TEST(SlPreprocess, NothingReachesStdoutOrStderr) {
  TempDir t;
  std::string bad = t.write("bad.sl", "#include \"x.h\"\n#error e\n#if\n#bogus\n");
  std::string good = t.write("good.sl", "#warning w\nfloat g;\n");
  std::string log = (t.p / "captured").string();
  fflush(stdout);
  fflush(stderr);
  int saved_out = dup(1), saved_err = dup(2);
  FILE* f = fopen(log.c_str(), "w");
  dup2(fileno(f), 1);
  dup2(fileno(f), 2);
  PreprocessResult r1 = run(bad);
  PreprocessResult r2 = run(good, {}, {{"-bad name", "1"}});
  PreprocessResult r3 = run(t.dir("missing.sl"));
  fflush(stdout);
  fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  fclose(f);
  EXPECT_FALSE(r1.ok);
  EXPECT_FALSE(r1.errors.empty());
  EXPECT_FALSE(r2.ok);
  EXPECT_FALSE(r3.ok);
  EXPECT_EQ(fs::file_size(log), 0u);
}

TEST(SlPreprocess, HeaderOnlyInIncludeEnvironmentVariableIsAnError) {
  TempDir t;
  std::string sl = t.write("src/e.sl", "#include \"envonly.h\"\n");
  t.write("env/envonly.h", "float envonly;\n");
  const char* saved = std::getenv("INCLUDE");
  std::string saved_value = saved ? saved : "";
  setenv("INCLUDE", t.dir("env").c_str(), 1);
  PreprocessResult r = run(sl);
  saved ? setenv("INCLUDE", saved_value.c_str(), 1) : unsetenv("INCLUDE");
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_TRUE(r.errors[0].starts_with(sl + ":1: ")) << r.errors[0];
  EXPECT_TRUE(contains(r.errors[0], "INCLUDE environment variable")) << r.errors[0];
}

TEST(SlPreprocess, ConcurrentCallsAreSerialised) {
  TempDir t;
  std::string sl = t.write("p.sl", "#include \"p.h\"\nfloat p2 = P;\n");
  t.write("p.h", "#define P 2\n");
  PreprocessResult expected = run(sl);
  ASSERT_TRUE(expected.ok);
  std::vector<std::thread> threads;
  std::vector<int> same(4, 0);
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < 20; ++k) {
        PreprocessResult r = run(sl);
        same[i] += r.ok && r.text == expected.text && r.included_files == expected.included_files;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(same, std::vector<int>(4, 20));
}

// ---------------------------------------------------------------------------------------------
// The public corpus: every .sl file, with the include folder and its own folder.

// The headers a corpus file names (the corpus has no nested or conditional includes).
std::vector<std::string> expected_files(const fs::path& sl) {
  std::vector<std::string> files = {sl.string()};
  static const std::regex inc(R"re(^\s*#\s*include\s+"([^"]+)")re");
  std::ifstream f(sl);
  for (std::string l; std::getline(f, l);) {
    std::smatch m;
    if (!std::regex_search(l, m, inc)) continue;
    for (const fs::path& dir : {sl.parent_path(), fs::path(kCorpus) / "include"})
      if (fs::exists(dir / m[1].str())) {
        files.push_back(fs::canonical(dir / m[1].str()).string());
        break;
      }
  }
  return files;
}

std::set<std::string> macro_names(const std::vector<std::string>& files) {
  static const std::regex def(R"(^\s*#\s*define\s+(\w+))");
  std::set<std::string> names;
  for (const auto& file : files) {
    std::ifstream f(file);
    for (std::string l; std::getline(f, l);) {
      std::smatch m;
      if (std::regex_search(l, m, def)) names.insert(m[1]);
    }
  }
  return names;
}

std::vector<std::string> file_lines(const std::string& file) {
  std::vector<std::string> lines;
  std::ifstream f(file);
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

// Each output line comes from its mapped source line: its first token is there, or a macro is.
void expect_lines_map_back(const PreprocessResult& r, const std::string& sl) {
  std::set<std::string> macros = macro_names(r.included_files);
  static const std::regex token(R"([A-Za-z_]\w*|\d+\.?\d*|\S)");
  for (const auto& ml : map_lines(r.text)) {
    std::smatch m;
    if (!std::regex_search(ml.text, m, token)) continue;
    std::vector<std::string> src = file_lines(ml.loc.file);
    ASSERT_TRUE(ml.loc.line >= 1 && ml.loc.line <= int(src.size())) << sl << " " << ml.loc;
    const std::string& line = src[ml.loc.line - 1];
    bool from_macro = std::any_of(macros.begin(), macros.end(), [&](const std::string& n) {
      return std::regex_search(line, std::regex("\\b" + n + "\\b"));
    });
    EXPECT_TRUE(contains(line, m[0]) || from_macro)
        << sl << ": " << ml.loc << " gave \"" << ml.text << "\" from \"" << line << "\"";
  }
}

TEST(SlPreprocess, EveryCorpusShaderPreprocesses) {
  if (!fs::exists(kCorpus)) GTEST_SKIP() << kCorpus << " is not here";
  int files = 0, with_includes = 0;
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (e.path().extension() != ".sl") continue;
    ++files;
    std::string sl = fs::canonical(e.path()).string();
    PreprocessResult r =
        run(sl, {std::string(kCorpus) + "/include", e.path().parent_path().string()});
    EXPECT_TRUE(r.ok) << sl << ": " << first_error(r);
    EXPECT_TRUE(r.warnings.empty()) << sl << ": " << (r.warnings.empty() ? "" : r.warnings[0]);
    EXPECT_TRUE(r.text.starts_with("#line 1 \"" + sl + "\"\n")) << sl;
    EXPECT_EQ(r.included_files, expected_files(sl)) << sl;
    with_includes += r.included_files.size() > 1;
    expect_lines_map_back(r, sl);
  }
  EXPECT_GE(files, 40);
  EXPECT_EQ(with_includes, 4);  // pinkGranite, cd, SpaceTest, DPBlueMarble
}

}  // namespace
}  // namespace reyes::sl
