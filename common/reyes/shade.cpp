#include "common/reyes/shade.h"

#include <cmath>

#include "common/shading/surface_shader.h"

namespace reyes {

void shade_grid(const Scene& scene, const Attributes& attrs, Grid& g) {
  std::vector<const LightShader*> lights;
  lights.reserve(attrs.lights.size());
  for (int i : attrs.lights) lights.push_back(&scene.lights[i]);
  attrs.surface->shade(g, lights, scene.camera.perspective());
  // A shader result that is not finite (NaN or Inf inputs) must not poison the filter.
  for (size_t i = 0; i < g.Ci.size(); ++i) {
    if (!is_finite(g.Ci[i])) g.Ci[i] = Color(0.0f);
    if (!is_finite(g.Oi[i])) g.Oi[i] = Color(1.0f);
  }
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

}  // namespace reyes
