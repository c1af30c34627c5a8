#include "tests/test_util.h"

namespace reyes::test {

BuildResult load_text(const std::string& rib, Diagnostics& diag, const std::string& root) {
  diag.set_quiet(true);
  return load_rib_text(rib, "test.rib", root, diag);
}

Rendered render_text(const std::string& rib, RenderSettings settings) {
  Rendered r;
  Diagnostics diag;
  r.built = load_text(rib, diag);
  EXPECT_TRUE(r.built.ok()) << (r.built.errors.empty() ? "" : r.built.errors[0]);
  EXPECT_FALSE(r.built.frames.empty()) << "the scene has no frame";
  if (r.built.frames.empty()) return r;
  settings.keep_depth = true;  // tests compare depths that no display writes
  r.frame = render_frame(*r.built.frames[0], settings);
  r.warnings = diag.warnings();
  return r;
}

}  // namespace reyes::test

namespace reyes::test {

int interior_partial_pixels(const FrameImage& im) {
  const PixelRect& r = im.rect();
  auto full = [&](int x, int y) { return pixel(im, x, y, 3) == 1.0f; };
  int cracks = 0;
  for (int y = r.y0 + 3; y < r.y1 - 3; ++y)
    for (int x = r.x0 + 3; x < r.x1 - 3; ++x) {
      if (full(x, y)) continue;
      bool inside = true;
      for (int dy = -3; dy <= 3; dy += 3)
        for (int dx = -3; dx <= 3; dx += 3)
          inside = inside && ((dx == 0 && dy == 0) || full(x + dx, y + dy));
      cracks += inside;
    }
  return cracks;
}

}  // namespace reyes::test
