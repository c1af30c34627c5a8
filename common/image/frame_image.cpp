#include "common/image/frame_image.h"

#include <algorithm>
#include <limits>

namespace reyes {

FrameImage::FrameImage(const PixelRect& rect, int aov_floats, bool deep, bool depth)
    : rect_(rect),
      rgba_(size_t(rect.width()) * rect.height() * 4, 0.0f),
      z_(depth ? size_t(rect.width()) * rect.height() : 0, std::numeric_limits<float>::infinity()),
      aov_floats_(aov_floats),
      aov_(size_t(rect.width()) * rect.height() * aov_floats, 0.0f),
      keeps_deep_(deep) {}

FrameImage FrameImage::for_displays(const PixelRect& rect, int aov_floats,
                                    const std::vector<DisplaySpec>& displays,
                                    const Options& options) {
  FrameImage f;
  f.rect_ = rect;
  f.aov_floats_ = aov_floats;
  f.keeps_deep_ = wants_deep(displays);
  f.for_displays_ = true;
  for (const DisplaySpec& d : displays)
    if (d.is_deep())
      f.encoded_.emplace_back();
    else
      f.encoded_.emplace_back(std::in_place, d, options, rect, aov_floats, d.name);
  return f;
}

const EncodedDisplay* FrameImage::encoded(size_t index) const {
  return index < encoded_.size() && encoded_[index] ? &*encoded_[index] : nullptr;
}

DeepPixels FrameImage::deep() const {
  if (!keeps_deep_) return {};
  return stitch_deep(rect_, deep_tiles_);
}

void FrameImage::place(Tile&& t) {
  if (keeps_deep_ && !t.deep.empty()) deep_tiles_.push_back(std::move(t.deep));
  t.deep = {};
  place(static_cast<const Tile&>(t));
}

void FrameImage::place(const Tile& t) {
  if (keeps_deep_ && !t.deep.empty()) deep_tiles_.push_back(t.deep);
  if (has_floats()) place_floats(t);
  const PixelView view{t.rect, t.rgba.data(), t.z.empty() ? nullptr : t.z.data(),
                       t.aov.empty() ? nullptr : t.aov.data(), t.aov_floats};
  for (auto& e : encoded_)
    if (e) e->place(view);
}

void FrameImage::place_floats(const Tile& t) {
  const int W = rect_.width();
  for (int y = t.rect.y0; y < t.rect.y1; ++y) {
    if (y < rect_.y0 || y >= rect_.y1) continue;
    for (int x = t.rect.x0; x < t.rect.x1; ++x) {
      if (x < rect_.x0 || x >= rect_.x1) continue;
      size_t src = size_t(y - t.rect.y0) * t.rect.width() + (x - t.rect.x0);
      size_t dst = size_t(y - rect_.y0) * W + (x - rect_.x0);
      std::copy_n(&t.rgba[src * 4], 4, &rgba_[dst * 4]);
      if (!z_.empty()) z_[dst] = t.z[src];
      // A tile made without the frame's AOVs leaves them 0.
      if (aov_floats_ > 0 && t.aov_floats == aov_floats_)
        std::copy_n(&t.aov[src * aov_floats_], aov_floats_, &aov_[dst * aov_floats_]);
    }
  }
}

}  // namespace reyes
