#include "common/reyes/frame_setup.h"

#include <algorithm>
#include <cmath>

#include "common/core/math.h"
#include "common/core/sample_hash.h"
#include "common/reyes/piece.h"
#include "common/reyes/pixel_filter.h"

namespace reyes {

FrameSetup::FrameSetup(const Scene& scene) {
  const Camera& cam = scene.camera;
  area_ = cam.image_rect().grown(filter_apron(scene.options.filter));
  seed_ = mix32(static_cast<uint32_t>(scene.options.frame_number) * 0x9e3779b9U + 0x1234567U);
  cols_ = std::max(1, (area_.width() + cell_ - 1) / cell_);
  rows_ = std::max(1, (area_.height() + cell_ - 1) / cell_);
  cells_.resize(size_t(cols_) * rows_);
  near_.assign(scene.primitives.size(), 0.0f);
  for (uint32_t i = 0; i < scene.primitives.size(); ++i) {
    const Piece root = root_piece(&scene.primitives[i]);
    Box3 b = piece_bound(root);
    near_[i] = std::isfinite(b.lo.z) ? static_cast<float>(b.lo.z) : 0.0f;
    if (b.empty() || !b.finite() || b.hi.z < cam.near_clip() || b.lo.z > cam.far_clip()) {
      ++culled_;
      continue;
    }
    if (cam.perspective() && b.lo.z < cam.near_clip()) {
      if (cam.outside_frustum(b, area_))
        ++culled_;
      else
        everywhere_.push_back(i);
      continue;
    }
    Box3 r = cam.raster_bound(b);
    if (r.hi.x < area_.x0 || r.hi.y < area_.y0 || r.lo.x >= area_.x1 || r.lo.y >= area_.y1) {
      ++culled_;
      continue;
    }
    int cx0 = cell_of_x(r.lo.x), cx1 = cell_of_x(r.hi.x);
    int cy0 = cell_of_y(r.lo.y), cy1 = cell_of_y(r.hi.y);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) cells_[size_t(cy) * cols_ + cx].push_back(i);
  }
}

int FrameSetup::cell_of_x(double x) const {
  return floor_clamped((x - area_.x0) / cell_, 0, cols_ - 1);
}
int FrameSetup::cell_of_y(double y) const {
  return floor_clamped((y - area_.y0) / cell_, 0, rows_ - 1);
}

std::vector<uint32_t> FrameSetup::candidates(const PixelRect& region) const {
  std::vector<uint32_t> out = everywhere_;
  int cx0 = cell_of_x(region.x0), cx1 = cell_of_x(region.x1 - 1);
  int cy0 = cell_of_y(region.y0), cy1 = cell_of_y(region.y1 - 1);
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx) {
      const auto& c = cells_[size_t(cy) * cols_ + cx];
      out.insert(out.end(), c.begin(), c.end());
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::stable_sort(out.begin(), out.end(),
                   [&](uint32_t a, uint32_t b) { return near_[a] < near_[b]; });
  return out;
}

}  // namespace reyes
