#include "common/reyes/shade.h"

#include <cmath>
#include <cstring>

#include "common/core/sample_hash.h"
#include "common/shading/aov_capture.h"
#include "common/shading/shader_messages.h"
#include "common/shading/shading_scratch.h"
#include "common/shading/surface_shader.h"
#include "common/shading/vm_shaders.h"

namespace reyes {

namespace {

uint64_t piece_seed(const Scene& scene, const Piece& piece, uint32_t frame_seed) {
  const uint32_t prim = static_cast<uint32_t>(piece.prim - scene.primitives.data());
  uint32_t h = hash_combine(frame_seed, prim);
  const double r[4] = {piece.range.u0, piece.range.u1, piece.range.v0, piece.range.v1};
  for (double x : r) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = hash_combine(hash_combine(h, static_cast<uint32_t>(bits)),
                     static_cast<uint32_t>(bits >> 32));
  }
  return (static_cast<uint64_t>(h) << 32) | hash_combine(h, 0x5eedU);
}

}  // namespace

void shade_grid(const Scene& scene, const Piece& piece, uint32_t frame_seed, Grid& g,
                const ShadeServices& services) {
  ShadingScratch local;
  ShadingScratch* scratch = services.scratch ? services.scratch : &local;
  scratch->begin_grid();
  const ScenePrimitive& prim = *piece.prim;
  const Attributes& attrs = *prim.attrs;
  ShadeContext ctx;
  ctx.lights.reserve(attrs.lights.size());
  for (int i : attrs.lights) ctx.lights.push_back(&scene.lights[i]);
  ctx.perspective = scene.camera.perspective();
  ctx.camera = &scene.camera;
  ctx.spaces = &scene.spaces;
  ctx.camera_from_object = prim.object_to_camera();
  ctx.flip_normals = prim.shape->flip_normal;
  ctx.seed = piece_seed(scene, piece, frame_seed);
  ctx.loop_limit = scene.options.limits.shader_loop;
  ctx.scratch = scratch;
  ctx.textures = services.textures;
  ctx.warnings = services.warnings;
  ctx.print = services.print;
  ctx.texture_path = &scene.options.texture_path;
  ctx.map_roots = &scene.options.map_roots;
  ctx.shadow_bias = scene.options.shadow_bias;
  const std::vector<AovChannel>& aovs = scene.options.aovs;
  if (!aovs.empty()) {
    begin_aovs(aovs, g);
    ctx.aovs = &aovs;
  }
  ShaderMessages messages;  // runs kept for message passing, only when a later shader asks
  messages.keep_displacement =
      attrs.displacement && attrs.surface->reads_messages_from("displacement");
  messages.keep_surface = attrs.atmosphere && attrs.atmosphere->messages_read.count("surface") != 0;
  ctx.messages = &messages;
  if (attrs.displacement) {
    std::vector<Vec3> undisplaced;
    if (!attrs.true_displacement) undisplaced = g.P;
    run_displacement(*attrs.displacement, g, ctx);
    if (!attrs.true_displacement) g.P = std::move(undisplaced);  // bump only: the normals stay
  }
  attrs.surface->shade(g, ctx);
  if (attrs.atmosphere) run_atmosphere(*attrs.atmosphere, g, ctx);
  // A shader result that is not finite (NaN or Inf inputs) must not poison the filter.
  for (size_t i = 0; i < g.Ci.size(); ++i) {
    if (!is_finite(g.Ci[i])) g.Ci[i] = Color(0.0f);
    if (!is_finite(g.Oi[i])) g.Oi[i] = Color(1.0f);
  }
  for (Vec3& p : g.P)
    if (!is_finite(p)) p = Vec3(NAN);  // displaced to nowhere: its micropolygons are skipped
  capture_grid_aovs(aovs, g);
  for (float& x : g.aov)
    if (!std::isfinite(x)) x = 0.0f;
}

void project_grid(const Camera& camera, Grid& g) {
  const size_t n = g.P.size();
  g.raster.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = g.P[i];
    if (camera.perspective() && !(p.z > 0.0f)) {
      g.raster[i] = Vec3(NAN);  // behind the eye: the micropolygons using it are skipped
      continue;
    }
    g.raster[i] = Vec3(camera.raster_from_camera(DVec3(p)));
  }
}

namespace {

template <class T>
void free_vector(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

}  // namespace

void shed_shading_inputs(Grid& g) {
  free_vector(g.dPdu);
  free_vector(g.dPdv);
  free_vector(g.N);
  free_vector(g.s);
  free_vector(g.t);
  free_vector(g.Cs.data);
  free_vector(g.Os.data);
  free_vector(g.user);
}

}  // namespace reyes
