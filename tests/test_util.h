#pragma once
// Helpers shared by the tests: render RIB text in-process and read pixels back.
#include <gtest/gtest.h>

#include <string>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes::test {

struct Rendered {
  BuildResult built;
  FrameResult frame;
  std::vector<std::string> warnings;
};

// Parses and renders the first frame of `rib` (its image keeps depth); fails the test on
// scene errors.
Rendered render_text(const std::string& rib, RenderSettings settings = {});

// Parses only.
BuildResult load_text(const std::string& rib, Diagnostics& diag,
                      const std::string& root = std::string(REYES_TEST_SCENES_DIR));

// The sum of alpha over the image: the covered area in pixels.
inline double coverage(const FrameImage& im) {
  double c = 0;
  for (size_t i = 3; i < im.rgba().size(); i += 4) c += im.rgba()[i];
  return c;
}

inline float pixel(const FrameImage& im, int x, int y, int c) {
  const PixelRect& r = im.rect();
  return im.rgba()[(size_t(y - r.y0) * r.width() + (x - r.x0)) * 4 + c];
}

// Pixels not wholly covered whose eight neighbours three pixels away all are: cracks between
// pieces of a surface (with a box filter, a constant shader and no transparency).
int interior_partial_pixels(const FrameImage& im);

}  // namespace reyes::test
