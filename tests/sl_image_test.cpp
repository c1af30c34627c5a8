// Images from shading-language shaders with known answers: a procedural surface whose
// pixels are its (s, t); a displacement of known height seen through a perspective camera;
// a displaced sphere the same bytes for any bucket size.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

namespace fs = std::filesystem;

// A scene folder with shaders beside the RIB.
class ShaderScene {
 public:
  ShaderScene() : dir_(fs::temp_directory_path() / ("sl_image_" + std::to_string(::getpid()) + "_" +
                                                     std::to_string(counter_++))) {
    fs::create_directories(dir_);
  }
  ~ShaderScene() { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  std::vector<float> render(const std::string& rib, std::optional<int> bucket = {}, int* width = nullptr) {
    write("scene.rib", rib);
    Diagnostics diag;
    diag.set_quiet(true);
    BuildResult r = load_rib_file(dir_ / "scene.rib", diag);
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0]);
    if (!r.ok()) return {};
    for (const auto& w : diag.warnings()) ADD_FAILURE() << "unexpected warning: " << w;
    RenderSettings s;
    s.threads = 2;
    s.bucket_size = bucket;
    FrameResult fr = render_frame(*r.frames[0], s);
    if (width) *width = fr.image.rect().width();
    return fr.image.rgba();
  }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
};

TEST(SlImage, PixelsAreTheAnalyticST) {
  ShaderScene sc;
  sc.write("st.sl", "surface st() { Oi = 1; Ci = color(s, t, 0); }\n");
  const int W = 32;
  std::vector<float> px = sc.render(R"(
Format 32 32 1
Projection "orthographic"
ScreenWindow -1 1 -1 1
PixelSamples 1 1
PixelFilter "box" 1 1
Hider "hidden" "jitter" [0]
Translate 0 0 1
WorldBegin
Surface "st"
Patch "bilinear" "P" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]
WorldEnd
)");
  ASSERT_EQ(px.size(), size_t(W * W * 4));
  double worst = 0;
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      const float* p = &px[(y * W + x) * 4];
      worst = std::max({worst, std::fabs(p[0] - (x + 0.5) / W), std::fabs(p[1] - (y + 0.5) / W),
                        static_cast<double>(std::fabs(p[2]))});
      EXPECT_FLOAT_EQ(p[3], 1.0f);
    }
  EXPECT_LT(worst, 1e-4);
}

// A square of half-size 0.5 at depth 2, displaced 0.25 towards the camera (fov 90, screen
// [-1, 1]): it covers (N * 0.5 / 1.75)^2 pixels instead of (N * 0.5 / 2)^2.
TEST(SlImage, DisplacementMovesAPlaneByItsHeight) {
  ShaderScene sc;
  sc.write("lift.sl", "displacement lift(float h = 0.25) { P += h * normalize(N); N = calculatenormal(P); }\n");
  auto scene = [](bool displaced) {
    return std::string(R"(
Format 100 100 1
Projection "perspective" "fov" 90
PixelSamples 4 4
WorldBegin
Attribute "displacementbound" "sphere" [0.3] "coordinatesystem" ["camera"]
)") + (displaced ? "Displacement \"lift\"\n" : "") + R"(
Surface "constant"
Patch "bilinear" "P" [-0.5 0.5 2  0.5 0.5 2  -0.5 -0.5 2  0.5 -0.5 2]
WorldEnd
)";
  };
  auto coverage = [](const std::vector<float>& px) {
    double a = 0;
    for (size_t i = 3; i < px.size(); i += 4) a += px[i];
    return a;
  };
  const double flat = coverage(sc.render(scene(false), 16));
  const double lifted = coverage(sc.render(scene(true), 16));
  EXPECT_NEAR(flat, std::pow(100 * 0.5 / 2.0, 2), 0.01 * 625);
  EXPECT_NEAR(lifted, std::pow(100 * 0.5 / 1.75, 2), 0.01 * 816);
}

TEST(SlImage, DisplacedSphereSameBytesForAnyBucketSize) {
  ShaderScene sc;
  sc.write("bumps.sl", R"(displacement bumps(float Km = 0.8; float freq = 6) {
  float n = noise(transform("object", P) * freq) - 0.5;
  P += Km * n * normalize(N);
  N = calculatenormal(P);
})");
  // Per-point randomness is seeded by the grid, not by the bucket that shades it.
  sc.write("speckle.sl", "surface speckle() { normal Nf = faceforward(normalize(N), I);\n"
                         "  Oi = Os; Ci = Os * Cs * (0.5 + 0.5 * random()) * diffuse(Nf); }\n");
  const std::string rib = R"(
Format 96 96 1
Projection "perspective" "fov" 40
PixelSamples 2 2
Translate 0 0 5
WorldBegin
LightSource "distantlight" 1 "from" [1 1 -1] "to" [0 0 0]
Attribute "displacementbound" "sphere" [0.4]
Displacement "bumps"
Surface "speckle"
Sphere 1 -1 1 360
WorldEnd
)";
  const std::vector<float> small = sc.render(rib, 8);
  const std::vector<float> whole = sc.render(rib, 96);
  ASSERT_FALSE(small.empty());
  ASSERT_EQ(small.size(), whole.size());
  EXPECT_EQ(std::memcmp(small.data(), whole.data(), small.size() * sizeof(float)), 0);
  double a = 0;
  for (size_t i = 3; i < whole.size(); i += 4) a += whole[i];
  EXPECT_GT(a, 500.0);  // the sphere is there
}

}  // namespace
}  // namespace reyes
