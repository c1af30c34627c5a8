// Strings (RISpec 3.2 section 15.5): concat, format, printf, match. Strings are one value
// per grid; format() and printf() read varying values at each running point (printf prints
// one line per point, at most kMaxPrintLines per call and grid).
#include <cstdio>
#include <regex>
#include <string>

#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"

namespace reyes::shadeops {

namespace {

constexpr int kMaxPrintLines = 64;

std::string number(const std::string& spec, float v) {
  char buf[64];
  std::string s = spec;
  char conv = s.back();
  if (conv == 'd' || conv == 'i') {
    s.back() = 'd';
    std::snprintf(buf, sizeof buf, s.c_str(), static_cast<int>(v));
  } else {
    if (conv != 'f' && conv != 'g' && conv != 'e') s.back() = 'f';
    std::snprintf(buf, sizeof buf, s.c_str(), static_cast<double>(v));
  }
  return buf;
}

// Formats RSL's printf text for point k: %f %g %e %d %s, %c %p %v %n (triples), %m.
std::string format_at(const ShaderRun& r, const std::string& fmt, const std::vector<int>& args, int k) {
  std::string out;
  size_t next = 0;
  for (size_t i = 0; i < fmt.size(); ++i) {
    if (fmt[i] != '%') {
      out += fmt[i];
      continue;
    }
    if (i + 1 < fmt.size() && fmt[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < fmt.size() && std::string("-+ #0123456789.").find(fmt[j]) != std::string::npos) ++j;
    if (j >= fmt.size()) break;
    std::string spec = fmt.substr(i, j - i + 1);
    i = j;
    if (next >= args.size()) continue;
    const int a = args[next++];
    if (r.program().regs[a].base == sl::Base::String) {
      out += r.str(a);
      continue;
    }
    std::string base = spec.substr(0, spec.size() - 1) + "f";
    const int comps = r.comps(a);
    const int per = std::string("cpvnm").find(spec.back()) != std::string::npos ? comps : 1;
    for (int c = 0; c < per; ++c) {
      if (c) out += ' ';
      out += number(per > 1 ? base : spec, r.reg(a, c)[r.varying(a) ? k : 0]);
    }
  }
  return out;
}

bool any_varying(const ShaderRun& r, const std::vector<int>& args) {
  for (int a : args)
    if (r.varying(a)) return true;
  return false;
}

int first_on(const ShaderRun& r) {
  for (int k = 0; k < r.n(); ++k)
    if (r.mask()[k]) return k;
  return 0;
}

void op_concat(ShaderRun& r, const sl::Instr& i) {
  std::string s;
  for (int a : i.args) s += r.str(a);
  r.str(i.dst) = s;
}

void op_format(ShaderRun& r, const sl::Instr& i) {
  std::vector<int> rest(i.args.begin() + 1, i.args.end());
  r.str(i.dst) = format_at(r, r.str(i.args[0]), rest, first_on(r));
}

void op_printf(ShaderRun& r, const sl::Instr& i) {
  std::vector<int> rest(i.args.begin() + 1, i.args.end());
  const std::string& fmt = r.str(i.args[0]);
  auto& print = r.env().print;
  if (!any_varying(r, rest)) {
    if (print) print(format_at(r, fmt, rest, 0));
  } else {
    int lines = 0;
    for (int k = 0; k < r.n() && lines < kMaxPrintLines; ++k)
      if (r.mask()[k] && print) print(format_at(r, fmt, rest, k)), ++lines;
  }
  if (i.dst >= 0) std::fill_n(r.reg(i.dst), r.lanes(i.dst), 1.0f);
}

// match(pattern, subject): 1 if the regular expression matches part of the subject.
void op_match(ShaderRun& r, const sl::Instr& i) {
  float v = 0.0f;
  try {
    v = std::regex_search(r.str(i.args[1]), std::regex(r.str(i.args[0]))) ? 1.0f : 0.0f;
  } catch (const std::regex_error&) {
    if (r.env().warn_once)
      r.env().warn_once(r.where(r.current().at) + ": match(): bad pattern \"" + r.str(i.args[0]) + "\"");
  }
  std::fill_n(r.reg(i.dst), r.lanes(i.dst), v);
}

}  // namespace

void register_string(Registry& r) {
  r.add("concat", op_concat);
  r.add("format", op_format);
  r.add("printf", op_printf);
  r.add("match", op_match);
}

}  // namespace reyes::shadeops
