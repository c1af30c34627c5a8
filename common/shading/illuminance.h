#pragma once
// The RSL lighting functions ambient(), diffuse() and specular() for the built-in C++
// surfaces, over lights already evaluated at the grid (GridLights: built-in or VM lights).
#include <vector>

#include "common/core/math.h"
#include "common/shading/grid_lights.h"

namespace reyes {

struct LightingResult {
  std::vector<Color> ambient, diffuse, specular;
};

// Accumulates the three sums. Nf must be normalized and face the viewer; V is
// -normalize(I). specular() uses the exponent 1/(roughness/8), as PRMan, BMRT, Aqsis and
// Pixie do. Lights marked __nondiffuse / __nonspecular are left out of those sums.
void illuminance(const std::vector<LightResult>& lights, const std::vector<Vec3>& Nf,
                 const std::vector<Vec3>& V, float roughness, bool want_diffuse, bool want_specular,
                 LightingResult& out);

}  // namespace reyes
