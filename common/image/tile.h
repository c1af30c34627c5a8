#pragma once
// A tile of final, filtered pixels for one bucket rectangle: colour and alpha (linear,
// premultiplied, before exposure and quantization) and depth.
#include <vector>

#include "common/core/box.h"
#include "common/image/deep_pixels.h"

namespace reyes {

struct Tile {
  PixelRect rect;           // full-frame raster coordinates
  std::vector<float> rgba;  // 4 floats per pixel, row-major
  std::vector<float> z;     // 1 float per pixel
  // Arbitrary output variables: aov_floats per pixel (Options::aovs), filtered like rgba.
  int aov_floats = 0;
  std::vector<float> aov;
  // Deep pixels over `rect`, only when a deepexr Display asks for them; else empty.
  DeepPixels deep;
  size_t pixels() const { return size_t(rect.width()) * rect.height(); }
};

// The whole image (the crop window) that tiles are placed into.
class FrameImage {
 public:
  FrameImage() = default;
  // `deep`: the frame keeps its tiles' deep pixels (a deepexr Display writes them); `depth`:
  // it keeps their depth (else z() is empty: a 1920x1080 frame's depth is 8 MB).
  explicit FrameImage(const PixelRect& rect, int aov_floats = 0, bool deep = false,
                      bool depth = true);
  // Placement only: tiles hold final pixels, so stitching has no seams to blend.
  void place(const Tile& tile);
  // The same, keeping the tile's deep pixels without a copy.
  void place(Tile&& tile);
  // The whole frame's deep pixels, stitched from the tiles placed (empty when not kept).
  DeepPixels deep() const;
  const PixelRect& rect() const { return rect_; }
  const std::vector<float>& rgba() const { return rgba_; }
  const std::vector<float>& z() const { return z_; }  // empty when not kept
  int aov_floats() const { return aov_floats_; }
  const std::vector<float>& aov() const { return aov_; }

 private:
  PixelRect rect_;
  std::vector<float> rgba_, z_;
  int aov_floats_ = 0;
  std::vector<float> aov_;
  bool keeps_deep_ = false;
  std::vector<DeepPixels> deep_tiles_;
};

}  // namespace reyes
