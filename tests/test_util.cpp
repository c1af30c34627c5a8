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
  r.frame = render_frame(*r.built.frames[0], settings);
  r.warnings = diag.warnings();
  return r;
}

}  // namespace reyes::test
