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

}  // namespace reyes
