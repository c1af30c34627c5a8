// Message passing and renderer state (RISpec 3.2 sections 15.8-15.9): surface(),
// displacement(), atmosphere(), lightsource(), incident(), opposite(); attribute(),
// option(), rendererinfo(); arraylength().
#include <algorithm>

#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"
#include "common/sl/builtins.h"

namespace reyes::shadeops {

namespace {

void set_result(ShaderRun& r, const sl::Instr& i, float v) {
  if (i.dst >= 0) std::fill_n(r.reg(i.dst), r.lanes(i.dst), v);
}

// Copies the variable `name` of another run (a parameter or a global) into output `out`.
bool read_from(const ShaderRun& other, const std::string& name, ShaderRun& r, int out) {
  int reg = -1;
  if (int k = other.find_param(name); k >= 0) reg = other.program().params[k].reg;
  else reg = other.global(name);
  if (reg < 0) return false;
  const auto& src = other.program().regs[reg];
  const auto& dst = r.program().regs[out];
  if (src.base == sl::Base::String || dst.base == sl::Base::String) {
    if (src.base != dst.base) return false;
    r.str(out) = other.str(reg);
    return true;
  }
  if (src.comps() != dst.comps()) return false;
  const int L = r.lanes(out);
  for (int c = 0; c < dst.comps(); ++c)
    for (int k = 0; k < L; ++k) r.reg(out, c)[k] = other.reg(reg, c)[other.varying(reg) ? std::min(k, other.n() - 1) : 0];
  return true;
}

void op_message(ShaderRun& r, const sl::Instr& i) {
  const std::string& fn = sl::builtins()[i.impl].name;
  const ShaderRun* other = nullptr;
  if (fn == "lightsource") {
    other = r.env().current_light;
  } else {
    auto it = r.env().others.find(fn == "incident" || fn == "opposite" ? "atmosphere" : fn);
    if (it != r.env().others.end()) other = it->second;
  }
  set_result(r, i, other && read_from(*other, r.str(i.args[0]), r, i.args[1]) ? 1.0f : 0.0f);
}

void put(ShaderRun& r, int out, const std::vector<float>& f, const std::string& s) {
  if (r.program().regs[out].base == sl::Base::String) {
    r.str(out) = s;
    return;
  }
  const int comps = r.comps(out);
  for (int c = 0; c < comps && c < static_cast<int>(f.size()); ++c)
    std::fill_n(r.reg(out, c), r.lanes(out), f[c]);
}

template <class Q>
void query(ShaderRun& r, const sl::Instr& i, Q ask) {
  std::vector<float> f;
  std::string s;
  const bool ok = ask(r.str(i.args[0]), f, s);
  const auto& reg = r.program().regs[i.args[1]];
  const bool fits = reg.base == sl::Base::String ? !s.empty() || f.empty()
                                                  : static_cast<int>(f.size()) >= reg.comps();
  if (ok && fits) put(r, i.args[1], f, s);
  set_result(r, i, ok && fits ? 1.0f : 0.0f);
}

void op_attribute(ShaderRun& r, const sl::Instr& i) {
  const StateQuery* q = r.env().state;
  query(r, i, [&](const std::string& n, std::vector<float>& f, std::string& s) {
    return q && q->attribute && q->attribute(n, f, s);
  });
}
void op_option(ShaderRun& r, const sl::Instr& i) {
  const StateQuery* q = r.env().state;
  query(r, i, [&](const std::string& n, std::vector<float>& f, std::string& s) {
    return q && q->option && q->option(n, f, s);
  });
}
void op_rendererinfo(ShaderRun& r, const sl::Instr& i) {
  query(r, i, [](const std::string& n, std::vector<float>& f, std::string& s) {
    if (n == "renderer") return s = "reyes-farm", true;
    if (n == "version") return f = {0, 1, 0, 0}, true;
    if (n == "versionstring") return s = REYES_VERSION, true;
    return false;
  });
}
void op_arraylength(ShaderRun& r, const sl::Instr& i) {
  set_result(r, i, static_cast<float>(std::max(r.program().regs[i.args[0]].array_len, 0)));
}

}  // namespace

void register_state(Registry& r) {
  r.add("message", op_message);
  r.add("attribute", op_attribute);
  r.add("option", op_option);
  r.add("rendererinfo", op_rendererinfo);
  r.add("arraylength", op_arraylength);
}

}  // namespace reyes::shadeops
