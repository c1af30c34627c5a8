#pragma once
// The RSL lighting functions ambient(), diffuse() and specular(), over a whole grid.
#include <vector>

#include "common/core/math.h"
#include "common/shading/light.h"

namespace reyes {

struct LightingResult {
  std::vector<Color> ambient, diffuse, specular;
};

// Evaluates each light once per grid and accumulates the three sums. Nf must be
// normalized and face the viewer; V is -normalize(I). specular is skipped when
// roughness <= 0 is passed as "no specular" (want_specular false).
void illuminance(const std::vector<const LightShader*>& lights, const std::vector<Vec3>& P,
                 const std::vector<Vec3>& Nf, const std::vector<Vec3>& V, float roughness,
                 bool want_diffuse, bool want_specular, LightingResult& out);

}  // namespace reyes
