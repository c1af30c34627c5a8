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
  for (const auto& e : r.built.errors) ADD_FAILURE() << e;
  if (r.built.frames.empty()) {
    ADD_FAILURE() << "no frame";
    return r;
  }
  r.frame = render_frame(*r.built.frames[0], settings);
  r.warnings = diag.warnings();
  return r;
}

}  // namespace reyes::test
