// The shading-language VM: shaded points per second on one thread (items/s) for plastic.sl
// under three .sl lights against the same shading written by hand in C++, a 4-octave
// fractal-noise surface, and a whole frame of scenes/demo.rib.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/reyes/frame_renderer.h"
#include "common/reyes/grid.h"
#include "common/rib/params.h"
#include "common/rib/scene_loader.h"
#include "common/shading/light.h"
#include "common/shading/noise.h"
#include "common/shading/shader_instance.h"
#include "common/shading/shading_scratch.h"
#include "common/shading/surface_shader.h"
#include "common/shading/vm_shaders.h"
#include "common/sl/compile.h"

namespace reyes {
namespace {

// A (res x res)-point patch of a unit sphere at z = 5 facing the camera (camera space), with
// the camera and every light at the origin looking down +z: all points are lit by all lights.
Grid make_grid(int res) {
  Grid g;
  g.nu = g.nv = res - 1;
  const int n = g.size();
  g.P.resize(n), g.dPdu.resize(n), g.dPdv.resize(n), g.N.resize(n), g.Ng.resize(n);
  g.u.resize(n), g.v.resize(n), g.s.resize(n), g.t.resize(n);
  g.du = 1.0f / float(g.nu), g.dv = 1.0f / float(g.nv);
  const float span = 1.2f;  // radians of longitude / latitude covered
  for (int j = 0; j <= g.nv; ++j)
    for (int i = 0; i <= g.nu; ++i) {
      const int k = g.index(i, j);
      const float u = float(i) * g.du, v = float(j) * g.dv;
      const float th = (u - 0.5f) * span, ph = (v - 0.5f) * span;
      const Vec3 nrm(std::sin(th) * std::cos(ph), std::sin(ph), -std::cos(th) * std::cos(ph));
      g.P[k] = Vec3(0, 0, 5) + nrm;
      g.N[k] = g.Ng[k] = nrm;
      g.dPdu[k] = span * Vec3(std::cos(th) * std::cos(ph), 0, std::sin(th) * std::cos(ph));
      g.dPdv[k] = span * Vec3(-std::sin(th) * std::sin(ph), std::cos(ph), std::cos(th) * std::sin(ph));
      g.u[k] = g.s[k] = u;
      g.v[k] = g.t[k] = v;
    }
  g.Cs.set_uniform(Color(0.85f, 0.25f, 0.12f));
  g.Os.set_uniform(Color(1.0f));
  g.Ci.resize(n), g.Oi.resize(n);
  return g;
}

std::shared_ptr<const sl::Program> compile_shipped(const std::string& name) {
  const std::string dir = REYES_SHADER_DIR;
  sl::CompileResult r = sl::compile_file(dir + "/" + name + ".sl", {dir});
  if (!r.program) throw std::runtime_error(name + ": " + r.first_error());
  return r.program;
}

std::shared_ptr<const ShaderInstance> instance(std::shared_ptr<const sl::Program> p) {
  return make_shader_instance(std::move(p), ParamList(), Mat4(1.0), SourceLoc{"bench", 0}, nullptr);
}

// distantlight, pointlight, spotlight (shaders/*.sl) with their default parameters
// (identity shader space).
std::vector<LightShader> make_lights() {
  std::vector<LightShader> ls(3);
  ls[0].name = "distantlight";
  ls[1].name = "pointlight";
  ls[2].name = "spotlight";
  for (LightShader& l : ls) l.vm = instance(compile_shipped(l.name));
  return ls;
}

// The same plastic under the same three lights (defaults: from (0,0,0), to (0,0,1), cone
// 30 degrees, delta 5, beam 2), written by hand in C++ over the grid: the ceiling the VM is
// measured against.
class CppPlastic : public SurfaceShader {
 public:
  const std::string& name() const override { return name_; }
  void shade(Grid& g, const ShadeContext&) const override {
    const float cos_out = std::cos(float(radians(30.0))), cos_in = std::cos(float(radians(25.0)));
    const size_t n = g.P.size();
    for (size_t k = 0; k < n; ++k) {
      const Vec3 P = g.P[k];
      Vec3 N = glm::normalize(g.N[k]);
      const Vec3 I = glm::normalize(P);
      if (glm::dot(I, g.Ng[k]) >= 0.0f) N = -N;
      const Vec3 V = -I;
      Color diff(0.0f), spec(0.0f);
      auto add = [&](Vec3 L, Color Cl) {
        const float len = glm::length(L);
        if (len <= 0.0f) return;
        L /= len;
        const float nl = glm::dot(N, L);
        if (nl <= 0.0f) return;
        diff += Cl * nl;
        const Vec3 H = glm::normalize(L + V);
        spec += Cl * std::pow(std::max(0.0f, glm::dot(N, H)), 8.0f / 0.1f);
      };
      add(Vec3(0, 0, -1), Color(1.0f));                      // distant, along +z
      const Vec3 d = -P;                                      // point and spot at the origin
      const float d2 = glm::dot(d, d);
      add(d, Color(1.0f / d2));
      const float ca = glm::dot(-d, Vec3(0, 0, 1)) / std::sqrt(d2);
      if (ca > cos_out) {
        const float t = std::clamp((ca - cos_out) / (cos_in - cos_out), 0.0f, 1.0f);
        add(d, Color(ca * ca / d2 * t * t * (3 - 2 * t)));
      }
      const Color cs = g.Cs[k];
      g.Oi[k] = g.Os[k];
      g.Ci[k] = g.Os[k] * (cs * (0.5f * diff) + 0.5f * spec);
    }
  }

 private:
  std::string name_ = "cpp plastic";
};

// Bytes of VM registers one ShaderRun of `p` allocates (and zeroes) for n points.
double arena_bytes(const sl::Program& p, int n) {
  size_t total = 0;
  for (const sl::Reg& r : p.regs) total += size_t(r.comps()) * (r.varying ? size_t(n) : 1);
  return double(total * sizeof(float));
}

enum class Surf { CppPlastic, VmPlastic, VmFbm };

const char* kFbm =
    "surface fbm() { float f = 0, a = 1, i; point p = transform(\"shader\", P) * 4;"
    " for (i = 0; i < 4; i += 1) { f += a * noise(p); p *= 2; a *= 0.5; } Ci = f; Oi = 1; }";

std::shared_ptr<const SurfaceShader> make_surface(Surf s) {
  switch (s) {
    case Surf::CppPlastic: return std::make_shared<CppPlastic>();
    case Surf::VmPlastic: return make_vm_surface(instance(compile_shipped("plastic")));
    case Surf::VmFbm: {
      sl::CompileResult r = sl::compile_text(kFbm, "fbm.sl");
      if (!r.program) throw std::runtime_error("fbm: " + r.first_error());
      return make_vm_surface(instance(r.program));
    }
  }
  return nullptr;
}

void BM_ShadeGrid(benchmark::State& state, Surf surf) {
  const int res = static_cast<int>(state.range(0));
  Grid g = make_grid(res);
  std::shared_ptr<const SurfaceShader> shader;
  std::vector<LightShader> lights;
  try {
    shader = make_surface(surf);
    if (surf == Surf::VmPlastic) lights = make_lights();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  ShadeContext ctx;
  for (const LightShader& l : lights) ctx.lights.push_back(&l);
  ShadingScratch scratch;  // reused grid after grid, as the bucket renderer does
  ctx.scratch = &scratch;
  for (auto _ : state) {
    scratch.begin_grid();
    shader->shade(g, ctx);
    benchmark::DoNotOptimize(g.Ci.data());
    benchmark::ClobberMemory();
  }
  // A digest of the result, to check that the VM and the C++ reference shade the same.
  double sum = 0;
  for (const Color& c : g.Ci) sum += c.x + c.y + c.z;
  state.counters["Ci_mean"] = sum / (3.0 * double(g.Ci.size()));
  // VM register memory allocated per shade (surface run plus one run per .sl light).
  double arena = 0;
  if (surf == Surf::VmPlastic) arena += arena_bytes(*compile_shipped("plastic"), g.size());
  if (surf == Surf::VmFbm) arena += arena_bytes(*sl::compile_text(kFbm, "fbm.sl").program, g.size());
  for (const LightShader& l : lights)
    if (l.vm && surf != Surf::CppPlastic) arena += arena_bytes(*l.vm->program, g.size());
  state.counters["vm_arena_KiB"] = arena / 1024.0;
  state.SetItemsProcessed(int64_t(state.iterations()) * g.size());
}
BENCHMARK_CAPTURE(BM_ShadeGrid, plastic_cpp_3lights, Surf::CppPlastic)->Arg(17)->Arg(33);
BENCHMARK_CAPTURE(BM_ShadeGrid, plastic_vm_3lights, Surf::VmPlastic)->Arg(17)->Arg(33);
BENCHMARK_CAPTURE(BM_ShadeGrid, fbm4_vm, Surf::VmFbm)->Arg(33);

// The same fBm written in C++ on the noise shadeop's one-point form, for scale: what a
// built-in surface doing this work would cost.
void BM_ShadeGridFbmCpp(benchmark::State& state) {
  const int res = static_cast<int>(state.range(0));
  Grid g = make_grid(res);
  const int n = g.size();
  for (auto _ : state) {
    for (int k = 0; k < n; ++k) {
      float p[3] = {4 * g.P[k].x, 4 * g.P[k].y, 4 * g.P[k].z};
      float f = 0, a = 1;
      for (int o = 0; o < 4; ++o, a *= 0.5f) {
        f += a * shadeops::noise_at(3, p, 0);
        p[0] *= 2, p[1] *= 2, p[2] *= 2;
      }
      g.Ci[k] = Color(f);
      g.Oi[k] = Color(1.0f);
    }
    benchmark::DoNotOptimize(g.Ci.data());
    benchmark::ClobberMemory();
  }
  double sum = 0;
  for (const Color& c : g.Ci) sum += c.x + c.y + c.z;
  state.counters["Ci_mean"] = sum / (3.0 * double(g.Ci.size()));
  state.SetItemsProcessed(int64_t(state.iterations()) * n);
}
BENCHMARK(BM_ShadeGridFbmCpp)->Arg(33);

// Whole frame of scenes/demo.rib on one thread: built-in shaders, and the shipped .sl ones
// through the shader search path. Items are diced micropolygons (about the shaded points).
void BM_FrameDemo(benchmark::State& state) {
  std::ifstream in(std::string(REYES_SCENES_DIR) + "/demo.rib");
  if (!in) {
    state.SkipWithError("scenes/demo.rib not found");
    return;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_text(text, "demo.rib", REYES_SCENES_DIR, diag);
  if (!r.ok() || r.frames.empty()) {
    state.SkipWithError(r.errors.empty() ? "demo.rib did not load" : r.errors[0].c_str());
    return;
  }
  RenderSettings settings;
  settings.threads = 1;
  uint64_t mp = 0;
  for (auto _ : state) {
    FrameResult fr = render_frame(*r.frames[0], settings);
    mp = fr.stats.micropolygons_diced;
    benchmark::DoNotOptimize(fr.image.rgba().data());
  }
  state.counters["micropolygons"] = static_cast<double>(mp);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(mp));
}
BENCHMARK(BM_FrameDemo)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace reyes
