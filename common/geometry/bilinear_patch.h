#pragma once
// A bilinear patch from four camera-space corners; also the form every polygon takes
// (a quad directly, other polygons as triangles with a collapsed corner).
#include <array>

#include "common/geometry/shape.h"

namespace reyes {

class BilinearPatch : public Shape {
 public:
  // Corners in order (0,0) (1,0) (0,1) (1,1).
  explicit BilinearPatch(const std::array<DVec3, 4>& corners, const char* kind = "Patch")
      : corners_(corners), kind_(kind) {}
  const char* kind() const override { return kind_; }
  Box3 bound(const ParamRange& r) const override;
  void eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const override;
  DVec3 point(double u, double v) const;

 private:
  std::array<DVec3, 4> corners_;
  const char* kind_;
};

}  // namespace reyes
