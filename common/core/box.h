#pragma once
// Axis-aligned boxes in camera or raster space.
#include <algorithm>
#include <limits>

#include "common/core/math.h"

namespace reyes {

struct Box3 {
  DVec3 lo{std::numeric_limits<double>::infinity()};
  DVec3 hi{-std::numeric_limits<double>::infinity()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void extend(const DVec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const Box3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  void pad(double r) {
    lo -= DVec3(r);
    hi += DVec3(r);
  }
  bool contains(const DVec3& p, double eps = 0.0) const {
    return p.x >= lo.x - eps && p.y >= lo.y - eps && p.z >= lo.z - eps && p.x <= hi.x + eps &&
           p.y <= hi.y + eps && p.z <= hi.z + eps;
  }
  bool finite() const { return is_finite(lo) && is_finite(hi); }
};

// Integer pixel rectangle, half open: [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  PixelRect grown(int r) const { return {x0 - r, y0 - r, x1 + r, y1 + r}; }
  bool operator==(const PixelRect&) const = default;
};

}  // namespace reyes
