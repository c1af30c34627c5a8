// The shipped standard shaders (shaders/*.sl, RISpec Appendix A, embedded in the binaries):
// plastic's highlight against its analytic profile; a scene of every standard surface under
// every standard light; parameters of the wrong size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

const char* kScene = R"(
Format 96 72 1
Projection "perspective" "fov" 40
PixelSamples 2 2
Translate 0 0 6
WorldBegin
LightSource "ambientlight" 1 "intensity" 0.2
LightSource "distantlight" 2 "from" [1 1 -1] "to" [0 0 0] "intensity" 0.7
LightSource "pointlight" 3 "from" [-2 2 -2] "intensity" 6
LightSource "spotlight" 4 "from" [0 3 -3] "to" [0 0 0] "intensity" 10 "coneangle" 0.5
AttributeBegin Translate -1.6 0.9 0 Color [1 0.5 0.2] Surface "plastic" "roughness" 0.2 Sphere 0.7 -0.7 0.7 360 AttributeEnd
AttributeBegin Translate 0 0.9 0 Color [0.3 0.8 0.4] Surface "matte" "Kd" 0.9 Sphere 0.7 -0.7 0.7 360 AttributeEnd
AttributeBegin Translate 1.6 0.9 0 Color [0.8 0.8 0.9] Surface "metal" "roughness" 0.05 Sphere 0.7 -0.7 0.7 360 AttributeEnd
AttributeBegin Translate -1.6 -0.9 0 Color [0.9 0.7 0.3] Surface "shinymetal" Sphere 0.7 -0.7 0.7 360 AttributeEnd
AttributeBegin Translate 0 -0.9 0 Color [0.2 0.3 0.9] Surface "paintedplastic" "Ks" 0.8 Sphere 0.7 -0.7 0.7 360 AttributeEnd
AttributeBegin Translate 1.6 -0.9 0 Color [0.9 0.2 0.2] Opacity [0.5 0.5 0.5] Surface "constant" Sphere 0.7 -0.7 0.7 360 AttributeEnd
WorldEnd
)";

std::vector<float> render(const std::string& text) {
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_text(text, "standard.rib", std::filesystem::temp_directory_path(), diag);
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0]);
  if (!r.ok() || r.frames.empty()) return {};
  RenderSettings settings;
  settings.threads = 2;
  return render_frame(*r.frames[0], settings).image.rgba();
}

// plastic's highlight against its analytic profile: an orthographic view of a unit sphere
// lit along the view direction, so at the point seen at screen radius r, N.L = N.H =
// sqrt(1 - r^2) and Ci = Kd N.L + Ks (N.H)^(1/(roughness/8)), the exponent PRMan, BMRT,
// Aqsis and Pixie use (the spec's text says 1/roughness, which would be 10, not 80, here).
TEST(StandardShaders, PlasticHighlightProfileIsAnalytic) {
  const int W = 64;
  const std::vector<float> px = render(R"(
Format 64 64 1
Projection "orthographic"
ScreenWindow -1 1 -1 1
PixelSamples 1 1
PixelFilter "box" 1 1
Hider "hidden" "jitter" [0]
ShadingRate 0.05
WorldBegin
LightSource "distantlight" 1 "from" [0 0 0] "to" [0 0 1]
Surface "plastic" "Ka" 0 "Kd" 0.5 "Ks" 0.5 "roughness" 0.1
Translate 0 0 3
Sphere 1 -1 1 360
WorldEnd
)");
  ASSERT_EQ(px.size(), size_t(W * W * 4));
  double worst = 0, worst_literal = 0;
  int n = 0;
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      const double sx = -1 + (x + 0.5) * 2.0 / W, sy = 1 - (y + 0.5) * 2.0 / W;
      const double r2 = sx * sx + sy * sy;
      if (r2 > 0.8) continue;  // away from the silhouette
      const double c = std::sqrt(1 - r2);
      const double want = 0.5 * c + 0.5 * std::pow(c, 80.0);
      const double literal = 0.5 * c + 0.5 * std::pow(c, 10.0);
      worst = std::max(worst, std::fabs(px[(y * W + x) * 4] - want));
      worst_literal = std::max(worst_literal, std::fabs(px[(y * W + x) * 4] - literal));
      ++n;
    }
  EXPECT_GT(n, 1500);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(worst_literal, 0.1);  // the spec's literal exponent is far from what we render
  std::printf("plastic highlight: worst |pixel - analytic| %.3g over %d pixels\n", worst, n);
}

// A value of the wrong size for a parameter keeps its default and says so.
TEST(StandardShaders, WrongSizedParameterWarns) {
  const std::string scene = std::string("Option \"searchpath\" \"shader\" \"") + REYES_SHADER_DIR +
                            "\"\n" + std::string(kScene).replace(std::string(kScene).find("\"matte\" \"Kd\" 0.9"), 16, "\"matte\" \"Kd\" [1 2]");
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_text(scene, "standard.rib", std::filesystem::temp_directory_path(), diag);
  ASSERT_TRUE(r.ok());
  bool warned = false;
  for (const auto& w : diag.warnings()) warned |= w.find("takes 1 value(s), given 2") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace reyes
