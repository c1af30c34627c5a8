#pragma once
// A bicubic patch in Bezier form (every basis is converted at load time), camera space.
// Bezier control points bound the surface (convex hull), for any sub-range too.
#include <array>

#include "common/geometry/shape.h"

namespace reyes {

class BicubicPatch : public Shape {
 public:
  // cp[v * 4 + u]
  explicit BicubicPatch(const std::array<DVec3, 16>& cp) : cp_(cp) {}
  const char* kind() const override { return "Patch"; }
  Box3 bound(const ParamRange& r) const override;
  int min_dice() const override { return 4; }
  void eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const override;

 private:
  std::array<DVec3, 16> cp_;
};

}  // namespace reyes
