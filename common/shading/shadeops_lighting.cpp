// Lighting (RISpec 3.2 sections 11.3 and 15.6): the light statements illuminance,
// illuminate and solar, and ambient, diffuse, specular, specularbrdf, phong. specular()
// uses the exponent 1/(roughness/8), as PRMan, BMRT, Aqsis and Pixie do (the spec's text
// says 1/roughness; practice differs and we follow practice).
#include <algorithm>
#include <cmath>

#include "common/shading/grid_lights.h"
#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"

namespace reyes::shadeops {

namespace {

using sl::Instr;

void warn(ShaderRun& r, const std::string& msg) {
  if (r.env().warn_once) r.env().warn_once(r.where(r.current().at) + ": " + msg);
}

// The lights at position register `pos` (the surface's N goes to lights that read it).
std::vector<LightResult>* lights_at(ShaderRun& r, int pos) {
  if (!r.env().lights) return nullptr;
  const int N = r.global("N");
  const float* P[3] = {r.reg(pos, 0), r.reg(pos, 1), r.reg(pos, 2)};
  static const float kZero[3] = {0, 0, 0};
  const float* Nn[3] = {kZero, kZero + 1, kZero + 2};
  if (N >= 0) Nn[0] = r.reg(N, 0), Nn[1] = r.reg(N, 1), Nn[2] = r.reg(N, 2);
  return &r.env().lights->at(r.env(), P, r.varying(pos), Nn, N >= 0 && r.varying(N));
}

// Category strings: "" all, "a" lights in category a, "-a" lights not in a; a list
// "a,b" (any of them).
bool category_matches(const std::string& cat, const LightResult& l) {
  if (cat.empty()) return true;
  const bool exclude = cat[0] == '-';
  const std::string body = exclude ? cat.substr(1) : cat;
  bool hit = false;
  for (size_t b = 0; b <= body.size();) {
    size_t e = body.find(',', b);
    if (e == std::string::npos) e = body.size();
    const std::string want = body.substr(b, e - b);
    hit |= std::find(l.categories.begin(), l.categories.end(), want) != l.categories.end();
    b = e + 1;
  }
  return exclude ? !hit : hit;
}

void set_global(ShaderRun& r, const char* name, const std::vector<float> (&v)[3]) {
  const int g = r.global(name);
  if (g < 0) return;
  for (int c = 0; c < 3; ++c) std::copy_n(v[c].begin(), r.lanes(g), r.reg(g, c));
}

// Accumulates into dst, for each non-ambient light, Cl times weight(k, L normalized).
template <class W>
void sum_lights(ShaderRun& r, int dst, bool diffuse_term, W weight) {
  const int L = r.lanes(dst);
  for (int c = 0; c < 3; ++c) std::fill_n(r.reg(dst, c), L, 0.0f);
  auto* lights = lights_at(r, r.global("P"));
  if (!lights) return;
  for (LightResult& l : *lights) {
    if (l.ambient || (diffuse_term ? l.nondiffuse : l.nonspecular)) continue;
    float* dr = r.reg(dst, 0);
    float* dg = r.reg(dst, 1);
    float* db = r.reg(dst, 2);
    for (int k = 0; k < L; ++k) {
      const float lx = l.L[0][k], ly = l.L[1][k], lz = l.L[2][k];
      const float l2 = lx * lx + ly * ly + lz * lz;
      if (!(l2 > 0.0f)) continue;
      const float inv = 1.0f / std::sqrt(l2);
      const float w = weight(k, Vec3(lx * inv, ly * inv, lz * inv));
      dr[k] += l.Cl[0][k] * w;
      dg[k] += l.Cl[1][k] * w;
      db[k] += l.Cl[2][k] * w;
    }
  }
}

std::vector<Vec3> normalized(const ShaderRun& r, int reg, int L) {
  std::vector<Vec3> out(L);
  const View3 v = view3(r, reg);
  for (int k = 0; k < L; ++k) {
    const Vec3 x = v[k];
    const float l2 = glm::dot(x, x);
    out[k] = l2 > 0.0f ? x * (1.0f / std::sqrt(l2)) : Vec3(0.0f);
  }
  return out;
}

void op_ambient(ShaderRun& r, const Instr& i) {
  const int L = r.lanes(i.dst);
  for (int c = 0; c < 3; ++c) std::fill_n(r.reg(i.dst, c), L, 0.0f);
  auto* lights = lights_at(r, r.global("P"));
  if (!lights) return;
  for (LightResult& l : *lights) {
    if (!l.ambient) continue;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < L; ++k) r.reg(i.dst, c)[k] += l.Cl[c][k];
  }
}

void op_diffuse(ShaderRun& r, const Instr& i) {
  const std::vector<Vec3> N = normalized(r, i.args[0], r.lanes(i.dst));
  sum_lights(r, i.dst, true, [&](int k, Vec3 Ln) { return std::max(0.0f, glm::dot(N[k], Ln)); });
}

void op_specular(ShaderRun& r, const Instr& i) {
  const int L = r.lanes(i.dst);
  const std::vector<Vec3> N = normalized(r, i.args[0], L), V = normalized(r, i.args[1], L);
  sum_lights(r, i.dst, false, [&](int k, Vec3 Ln) {
    if (glm::dot(N[k], Ln) <= 0.0f) return 0.0f;  // the cone: the hemisphere around N
    const float rough = load1(r, i.args[2], k);
    const float e = rough > 0.0f ? 8.0f / rough : 1e6f;
    Vec3 H = Ln + V[k];
    const float hl = glm::length(H);
    if (hl <= 0.0f) return 0.0f;
    return std::pow(std::max(0.0f, glm::dot(N[k], H / hl)), e);
  });
}

void op_phong(ShaderRun& r, const Instr& i) {
  const int L = r.lanes(i.dst);
  const std::vector<Vec3> N = normalized(r, i.args[0], L), V = normalized(r, i.args[1], L);
  sum_lights(r, i.dst, false, [&](int k, Vec3 Ln) {
    if (glm::dot(N[k], Ln) <= 0.0f) return 0.0f;
    Vec3 R = -V[k] - 2.0f * glm::dot(-V[k], N[k]) * N[k];
    return std::pow(std::max(0.0f, glm::dot(R, Ln)), load1(r, i.args[2], k));
  });
}

void op_specularbrdf(ShaderRun& r, const Instr& i) {
  each(r, i.dst, [&](int k) {
    Vec3 Ln = glm::normalize(load3(r, i.args[0], k)), N = glm::normalize(load3(r, i.args[1], k));
    Vec3 V = glm::normalize(load3(r, i.args[2], k));
    const float rough = load1(r, i.args[3], k);
    Vec3 H = Ln + V;
    float hl = glm::length(H);
    float v = hl > 0.0f && rough > 0.0f ? std::pow(std::max(0.0f, glm::dot(N, H / hl)), 8.0f / rough) : 0.0f;
    if (!std::isfinite(v)) v = 0.0f;
    store3(r, i.dst, k, Vec3(v));
  });
}

void op_trace(ShaderRun& r, const Instr& i) {
  warn(r, "trace() returns 0: this renderer does not ray trace yet");
  each(r, i.dst, [&](int k) { store3(r, i.dst, k, Vec3(0.0f)); });
}

}  // namespace

void illuminance(ShaderRun& r, const Instr& i) {
  const int cat = i.args[0], pos = i.args[1], axis = i.args[2], angle = i.args[3];
  auto* lights = lights_at(r, pos);
  if (!lights) return;
  const int n = r.n();
  std::vector<uint8_t> on(n);
  for (LightResult& l : *lights) {
    if (l.ambient) continue;
    if (cat >= 0 && !category_matches(r.str(cat), l)) continue;
    for (int k = 0; k < n; ++k) {
      on[k] = 1;
      if (axis < 0) continue;
      Vec3 Lv(l.L[0][k], l.L[1][k], l.L[2][k]);
      Vec3 ax = load3(r, axis, k);
      const float ll = glm::length(Lv), al = glm::length(ax);
      const float cosa = std::cos(std::min(load1(r, angle, k), static_cast<float>(M_PI)));
      on[k] = ll > 0.0f && al > 0.0f && glm::dot(Lv, ax) >= cosa * ll * al;
    }
    set_global(r, "L", l.L);
    set_global(r, "Cl", l.Cl);
    set_global(r, "Ol", l.Ol);
    const ShaderRun* saved = r.env().current_light;
    r.env().current_light = l.run.get();
    r.run_block_where(i.blocks[0], on.data());
    r.env().current_light = saved;
  }
}

void illuminate(ShaderRun& r, const Instr& i, bool solar) {
  const int n = r.n();
  const int Lg = r.global("L");
  const int Ps = r.global("Ps");
  std::vector<uint8_t> on(n, 1);
  const int axis = solar ? i.args[0] : i.args[1];
  const int angle = solar ? i.args[1] : i.args[2];
  for (int k = 0; k < n; ++k) {
    Vec3 Lv;
    if (solar) Lv = axis >= 0 ? load3(r, axis, k) : Vec3(0.0f);
    else Lv = load3(r, Ps, k) - load3(r, i.args[0], k);
    store3(r, Lg, k, Lv);
    if (solar || axis < 0) continue;
    Vec3 ax = load3(r, axis, k);
    const float ll = glm::length(Lv), al = glm::length(ax);
    const float cosa = std::cos(std::min(load1(r, angle, k), static_cast<float>(M_PI)));
    on[k] = ll > 0.0f && al > 0.0f && glm::dot(Lv, ax) >= cosa * ll * al;
  }
  r.run_block_where(i.blocks[0], on.data());
}

void register_lighting(Registry& r) {
  r.add("ambient", op_ambient);
  r.add("diffuse", op_diffuse);
  r.add("specular", op_specular);
  r.add("phong", op_phong);
  r.add("specularbrdf", op_specularbrdf);
  r.add("trace", op_trace);
}

}  // namespace reyes::shadeops
