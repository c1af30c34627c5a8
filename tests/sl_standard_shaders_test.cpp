// The shipped shaders/*.sl (RISpec Appendix A) on the VM give the same pixels as the
// built-in C++ shaders, within 1e-4, for every standard surface under every standard light.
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

TEST(StandardShaders, VmMatchesBuiltIns) {
  const std::vector<float> builtin = render(kScene);
  const std::string vm_scene =
      std::string("Option \"searchpath\" \"shader\" \"") + REYES_SHADER_DIR + "\"\n" + kScene;
  const std::vector<float> vm = render(vm_scene);
  ASSERT_EQ(builtin.size(), vm.size());
  ASSERT_FALSE(vm.empty());
  double worst = 0, sum = 0;
  for (size_t i = 0; i < vm.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::fabs(vm[i] - builtin[i])));
    sum += builtin[i];
  }
  EXPECT_GT(sum, 100.0);  // the scene is lit: the comparison means something
  EXPECT_LT(worst, 1e-4);
  RecordProperty("worst_difference", std::to_string(worst));
  std::printf("worst pixel difference VM vs built-in: %.3g\n", worst);
}

// The shipped shaders really run on the VM (not the built-ins) when on the search path.
TEST(StandardShaders, SearchPathSelectsTheVm) {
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
