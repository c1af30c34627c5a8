#pragma once
// Per-frame work shared (read-only) by every bucket: each primitive's raster bound and a
// coarse spatial index from screen cells to the primitives that may touch them.
#include <cstdint>
#include <vector>

#include "common/core/box.h"
#include "common/scene/scene.h"

namespace reyes {

class FrameSetup {
 public:
  explicit FrameSetup(const Scene& scene);
  // Indices of primitives whose bound may touch `region`, nearest first (by the near side of
  // their bounds; then in scene order): the same order in every bucket, and front to back,
  // so that occlusion culling finds what is hidden.
  std::vector<uint32_t> candidates(const PixelRect& region) const;
  uint32_t seed() const { return seed_; }
  // Primitives culled for the whole frame (behind the camera, outside the image, NaN).
  size_t culled() const { return culled_; }

 private:
  int cell_of_x(double x) const;
  int cell_of_y(double y) const;

  PixelRect area_;  // the image plus the widest apron
  int cell_ = 32, cols_ = 1, rows_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
  std::vector<uint32_t> everywhere_;  // straddle the eye plane: no raster bound
  std::vector<float> near_;           // each primitive's nearest camera depth
  size_t culled_ = 0;
  uint32_t seed_ = 0;
};

}  // namespace reyes
