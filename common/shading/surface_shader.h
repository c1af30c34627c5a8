#pragma once
// A surface shader runs once per grid and writes Ci and Oi at every vertex.
#include <memory>
#include <string>
#include <vector>

#include "common/core/diagnostics.h"
#include "common/reyes/grid.h"
#include "common/shading/light.h"

namespace reyes {

class ParamList;

class SurfaceShader {
 public:
  virtual ~SurfaceShader() = default;
  virtual const std::string& name() const = 0;
  // Grid inputs: P, N, Ng, Cs, Os, s, t (camera space). Outputs: Ci, Oi.
  virtual void shade(Grid& grid, const std::vector<const LightShader*>& lights,
                     bool perspective) const = 0;
};

// The RenderMan standard surfaces (RISpec Appendix A) built in: constant, matte, metal,
// shinymetal, plastic, paintedplastic, defaultsurface, null. Returns nullptr for other
// names. Reads its parameters from `params` (and marks them used).
std::shared_ptr<const SurfaceShader> make_standard_surface(const std::string& name,
                                                           const ParamList& params);

}  // namespace reyes
