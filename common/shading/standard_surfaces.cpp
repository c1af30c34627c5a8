// The standard surface shaders of RISpec Appendix A, written as loops over the grid.
#include <cmath>

#include "common/rib/params.h"
#include "common/shading/grid_binding.h"
#include "common/shading/illuminance.h"
#include "common/shading/shading_scratch.h"
#include "common/shading/surface_shader.h"

namespace reyes {

namespace {

// Nf = faceforward(normalize(N), I) and V = -normalize(I), for every vertex.
void facing_vectors(const Grid& g, bool perspective, std::vector<Vec3>& Nf, std::vector<Vec3>& V) {
  const size_t n = g.P.size();
  Nf.resize(n);
  V.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec3 I = perspective ? g.P[i] : Vec3(0.0f, 0.0f, 1.0f);
    float il = glm::length(I);
    Vec3 In = il > 0.0f ? I / il : Vec3(0.0f, 0.0f, 1.0f);
    Vec3 N = g.N[i];
    float nl = glm::length(N);
    N = nl > 0.0f ? N / nl : Vec3(0.0f, 0.0f, -1.0f);
    const Vec3& Ng = g.Ng[i];
    Nf[i] = glm::dot(In, Ng) < 0.0f ? N : -N;
    V[i] = -In;
  }
}

// Every light of the primitive at the grid's points (built-in lights in C++, lights written
// in the shading language on the VM), in the thread's reused scratch memory.
const std::vector<LightResult>& evaluate_lights(const Grid& g, const ShadeContext& ctx, ShadingScratch& sc) {
  const size_t n = g.P.size();
  sc.soa.resize(6 * n);
  for (size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) sc.soa[c * n + k] = g.P[k][c], sc.soa[(3 + c) * n + k] = g.N[k][c];
  const float* P[3] = {sc.soa.data(), sc.soa.data() + n, sc.soa.data() + 2 * n};
  const float* N[3] = {sc.soa.data() + 3 * n, sc.soa.data() + 4 * n, sc.soa.data() + 5 * n};
  sc.lights.reset(ctx.lights);
  return sc.lights.at(make_shading_env(g, ctx), P, true, N, true);
}

class StandardSurface : public SurfaceShader {
 public:
  explicit StandardSurface(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
};

class ConstantSurface : public StandardSurface {
 public:
  ConstantSurface() : StandardSurface("constant") {}
  void shade(Grid& g, const ShadeContext&) const override {
    const size_t n = g.P.size();
    g.Ci.resize(n);
    g.Oi.resize(n);
    for (size_t i = 0; i < n; ++i) {
      g.Oi[i] = g.Os[i];
      g.Ci[i] = g.Os[i] * g.Cs[i];
    }
  }
};

class NullSurface : public StandardSurface {
 public:
  NullSurface() : StandardSurface("null") {}
  // Writes no colour; the surface still occludes with its opacity (shadow and depth passes).
  void shade(Grid& g, const ShadeContext&) const override {
    const size_t n = g.P.size();
    g.Ci.assign(n, Color(0.0f));
    g.Oi.resize(n);
    for (size_t i = 0; i < n; ++i) g.Oi[i] = g.Os[i];
  }
};

class DefaultSurface : public StandardSurface {
 public:
  explicit DefaultSurface(const ParamList& p)
      : StandardSurface("defaultsurface"),
        Kd_(p.get_float("Kd", 0.8f)),
        Ka_(p.get_float("Ka", 0.2f)) {}
  void shade(Grid& g, const ShadeContext& ctx) const override {
    const bool perspective = ctx.perspective;
    const size_t n = g.P.size();
    g.Ci.resize(n);
    g.Oi.resize(n);
    for (size_t i = 0; i < n; ++i) {
      Vec3 I = perspective ? g.P[i] : Vec3(0.0f, 0.0f, 1.0f);
      float il = glm::length(I), nl = glm::length(g.N[i]);
      float d = (il > 0.0f && nl > 0.0f) ? glm::dot(I, g.N[i]) / (il * nl) : 0.0f;
      g.Oi[i] = g.Os[i];
      g.Ci[i] = g.Os[i] * g.Cs[i] * (Ka_ + Kd_ * d * d);
    }
  }

 private:
  float Kd_, Ka_;
};

// matte, metal, shinymetal, plastic and paintedplastic share one lighting model:
//   Ci = Os * (Cs * (Ka*ambient + Kd*diffuse) + specColor * Ks*specular)
// where metal-like shaders tint the specular by Cs and have no diffuse term.
class LitSurface : public StandardSurface {
 public:
  struct Params {
    float Ka = 1, Kd = 0, Ks = 0, roughness = 0.1f;
    Color specularcolor{1.0f};
    bool metal = false;  // specular tinted by Cs
  };
  LitSurface(std::string name, Params p) : StandardSurface(std::move(name)), p_(p) {}

  void shade(Grid& g, const ShadeContext& ctx) const override {
    const bool perspective = ctx.perspective;
    const size_t n = g.P.size();
    std::vector<Vec3> Nf, V;
    facing_vectors(g, perspective, Nf, V);
    LightingResult lr;
    const bool want_spec = p_.Ks != 0.0f;
    const bool want_diff = p_.Kd != 0.0f;
    ShadingScratch local;
    illuminance(evaluate_lights(g, ctx, ctx.scratch ? *ctx.scratch : local), Nf, V, p_.roughness, want_diff,
                want_spec, lr);
    g.Ci.resize(n);
    g.Oi.resize(n);
    for (size_t i = 0; i < n; ++i) {
      Color cs = g.Cs[i];
      Color c = cs * (p_.Ka * lr.ambient[i]);
      if (want_diff) c += cs * (p_.Kd * lr.diffuse[i]);
      if (want_spec) c += (p_.metal ? cs : p_.specularcolor) * (p_.Ks * lr.specular[i]);
      g.Oi[i] = g.Os[i];
      g.Ci[i] = g.Os[i] * c;
    }
  }

 private:
  Params p_;
};

}  // namespace

std::shared_ptr<const SurfaceShader> make_standard_surface(const std::string& name,
                                                           const ParamList& p) {
  if (name == "constant") return std::make_shared<ConstantSurface>();
  if (name == "null") return std::make_shared<NullSurface>();
  if (name == "defaultsurface") return std::make_shared<DefaultSurface>(p);
  LitSurface::Params lp;
  if (name == "matte") {
    lp.Ka = p.get_float("Ka", 1.0f);
    lp.Kd = p.get_float("Kd", 1.0f);
    return std::make_shared<LitSurface>(name, lp);
  }
  if (name == "metal" || name == "shinymetal") {
    lp.Ka = p.get_float("Ka", 1.0f);
    lp.Ks = p.get_float("Ks", 1.0f);
    lp.roughness = p.get_float("roughness", 0.1f);
    lp.metal = true;
    if (name == "shinymetal") {
      // Kr * environment(texturename): without an environment map the term is zero.
      p.mark_used("Kr");
      p.mark_used("texturename");
    }
    return std::make_shared<LitSurface>(name, lp);
  }
  if (name == "plastic" || name == "paintedplastic") {
    lp.Ka = p.get_float("Ka", 1.0f);
    lp.Kd = p.get_float("Kd", 0.5f);
    lp.Ks = p.get_float("Ks", 0.5f);
    lp.roughness = p.get_float("roughness", 0.1f);
    lp.specularcolor = p.get_color("specularcolor", Color(1.0f));
    if (name == "paintedplastic") p.mark_used("texturename");  // no texture: colour 1
    return std::make_shared<LitSurface>(name, lp);
  }
  return nullptr;
}

}  // namespace reyes
