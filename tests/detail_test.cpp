// Level of detail (Detail, DetailRange, RelativeDetail) and the built-in Geometry "teapot":
// which representation each distance draws, the cross-dissolve of a transition (the two
// representations cover the silhouette once between them, stratified per pixel), hidden
// representations never built, RelativeDetail, bad ranges, determinism; the teapot's patches
// against scenes/demo.rib, its silhouette and orientation, and unknown Geometry names.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/core/dissolve.h"
#include "common/geometry/teapot.h"
#include "common/scene/level_of_detail.h"
#include "tests/test_util.h"

namespace reyes {
namespace {

using test::load_text;
using test::pixel;
using test::render_text;

// 400 x 400 pixels, fov 90: 200 pixels per unit at depth 1. The Detail bound [-1 1]^3 at depth
// z projects (its near face at z - 1) to a square of 400 / (z - 1) pixels a side.
const char* kCamera =
    "Format 400 400 1\nProjection \"perspective\" \"fov\" 90\nPixelSamples 4 4\n"
    "PixelFilter \"box\" 1 1\n";

// Detail areas 400 (z 21), 1975 (z 10) and 6400 (z 6) fall inside the red, green and blue
// ranges; 800 (z = 1 + 400 / sqrt(800)) is halfway through the red-green transition.
const double kRedZ = 21, kGreenZ = 10, kBlueZ = 6, kTransitionZ = 1 + 400 / std::sqrt(800.0);

std::string three_representations(bool with_detail = true) {
  return std::string("AttributeBegin\n") + (with_detail ? "Detail [-1 1 -1 1 -1 1]\n" : "") +
         "DetailRange 0 0 600 1000\nColor [1 0 0]\nSphere 1 -1 1 360\n"
         "DetailRange 600 1000 3600 4400\nColor [0 1 0]\nSphere 1 -1 1 360\n"
         "DetailRange 3600 4400 1e38 1e38\nColor [0 0 1]\nSphere 1 -1 1 360\nAttributeEnd\n";
}

std::string lod_scene(double z, const std::string& options = "", bool with_detail = true) {
  std::ostringstream s;
  s.precision(17);
  s << kCamera << options << "WorldBegin\nSurface \"constant\"\nTranslate 0 0 " << z << "\n"
    << three_representations(with_detail) << "WorldEnd\n";
  return s.str();
}

struct Sums {
  double r = 0, g = 0, b = 0, a = 0;
};

Sums sums(const FrameImage& im) {
  Sums s;
  for (size_t k = 0; k < im.rgba().size(); k += 4) {
    s.r += im.rgba()[k];
    s.g += im.rgba()[k + 1];
    s.b += im.rgba()[k + 2];
    s.a += im.rgba()[k + 3];
  }
  return s;
}

size_t primitives_of(const std::string& rib, std::vector<std::string>* warnings = nullptr) {
  Diagnostics diag;
  BuildResult built = load_text(rib, diag);
  EXPECT_TRUE(built.ok()) << (built.errors.empty() ? "" : built.errors[0]);
  if (warnings) *warnings = diag.warnings();
  return built.frames.empty() ? 0 : built.frames[0]->primitives.size();
}

TEST(DetailTest, ChoosesTheRepresentationForEachDistance) {
  const Sums red = sums(render_text(lod_scene(kRedZ)).frame.image);
  EXPECT_GT(red.r, 100.0);
  EXPECT_EQ(red.g + red.b, 0.0);
  const Sums green = sums(render_text(lod_scene(kGreenZ)).frame.image);
  EXPECT_GT(green.g, 100.0);
  EXPECT_EQ(green.r + green.b, 0.0);
  const Sums blue = sums(render_text(lod_scene(kBlueZ)).frame.image);
  EXPECT_GT(blue.b, 100.0);
  EXPECT_EQ(blue.r + blue.g, 0.0);
}

TEST(DetailTest, HiddenRepresentationsAreNotBuilt) {
  EXPECT_EQ(primitives_of(lod_scene(kRedZ)), 1u);
  EXPECT_EQ(primitives_of(lod_scene(kGreenZ)), 1u);
  EXPECT_EQ(primitives_of(lod_scene(kBlueZ)), 1u);
  EXPECT_EQ(primitives_of(lod_scene(kTransitionZ)), 2u);  // red fading out, green fading in
  // A hidden representation's procedurals and instances are not expanded either.
  const std::string rib =
      std::string(kCamera) +
      "WorldBegin\nObjectBegin 1\nSphere 1 -1 1 360\nObjectEnd\n"
      "Translate 0 0 21\nDetail [-1 1 -1 1 -1 1]\nDetailRange 3600 4400 "
      "1e38 1e38\nObjectInstance 1\nProcedural \"DelayedReadArchive\" "
      "[\"no-such-file.rib\"] [-1 1 -1 1 -1 1]\nGeometry \"teapot\"\nWorldEnd\n";
  EXPECT_EQ(primitives_of(rib), 0u);
}

TEST(DetailTest, TransitionCoversTheSilhouetteOnce) {
  const Sums lod = sums(render_text(lod_scene(kTransitionZ)).frame.image);
  std::ostringstream plain;
  plain.precision(17);
  plain << kCamera << "WorldBegin\nSurface \"constant\"\nTranslate 0 0 " << kTransitionZ
        << "\nSphere 1 -1 1 360\nWorldEnd\n";
  const Sums ref = sums(render_text(plain.str()).frame.image);
  ASSERT_GT(ref.a, 300.0);
  EXPECT_NEAR((lod.r + lod.g) / ref.a, 1.0, 0.01);  // red and green share the silhouette
  EXPECT_NEAR(lod.a / ref.a, 1.0, 0.01);
  EXPECT_EQ(lod.b, 0.0);
  // Neither is complete alone: each has about half (importance 0.5 at this distance).
  EXPECT_NEAR(lod.r / ref.a, 0.5, 0.05);
  EXPECT_NEAR(lod.g / ref.a, 0.5, 0.05);
}

TEST(DetailTest, DissolveIsStratifiedWithinEachPixel) {
  // Halfway through the transition each covered pixel keeps 8 of its 16 samples red (9 or 7
  // where the per-pixel offset meets the threshold), not a binomial spread.
  const FrameImage im = render_text(lod_scene(kTransitionZ)).frame.image;
  int interior = 0;
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x) {
      if (pixel(im, x, y, 3) < 1.0f) continue;
      ++interior;
      ASSERT_NEAR(pixel(im, x, y, 0), 0.5, 1.0 / 16 + 1e-5) << x << " " << y;
    }
  EXPECT_GT(interior, 300);
}

TEST(DetailTest, RelativeDetailScalesTheChoice) {
  // At z 10 the detail is 1975 (green); x4 is 7900 (blue), x0.2 is 395 (red).
  const Sums more = sums(render_text(lod_scene(kGreenZ, "RelativeDetail 4\n")).frame.image);
  EXPECT_GT(more.b, 100.0);
  EXPECT_EQ(more.r + more.g, 0.0);
  const Sums less = sums(render_text(lod_scene(kGreenZ, "RelativeDetail 0.2\n")).frame.image);
  EXPECT_GT(less.r, 100.0);
  EXPECT_EQ(less.g + less.b, 0.0);
}

TEST(DetailTest, UnorderedDetailRangeIsAnErrorWithItsLocation) {
  for (const char* range : {"10 5 20 30", "0 0 30 20", "0 20 10 30"}) {
    Diagnostics diag;
    const std::string rib = std::string("WorldBegin\nDetail [-1 1 -1 1 -1 1]\nDetailRange ") +
                            range + "\nSphere 1 -1 1 360\nWorldEnd\n";
    BuildResult built = load_text(rib, diag);
    ASSERT_FALSE(built.ok()) << range;
    EXPECT_NE(built.errors[0].find("test.rib:3: DetailRange: values must not decrease"),
              std::string::npos)
        << built.errors[0];
  }
  Diagnostics diag;
  BuildResult built = load_text("RelativeDetail -1\n", diag);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.errors[0].find("test.rib:1: RelativeDetail:"), std::string::npos);
}

TEST(DetailTest, SameBytesForAnyBucketSize) {
  const std::string rib = lod_scene(kTransitionZ);
  RenderSettings small, large;
  small.bucket_size = 8;
  large.bucket_size = 32;
  const FrameImage a = render_text(rib, small).frame.image;
  const FrameImage b = render_text(rib, large).frame.image;
  ASSERT_EQ(a.rgba().size(), b.rgba().size());
  EXPECT_EQ(a.rgba(), b.rgba());
  EXPECT_GT(sums(a).r, 100.0);
}

TEST(DetailTest, WithoutDetailEveryRepresentationIsDrawn) {
  std::vector<std::string> warnings;
  EXPECT_EQ(primitives_of(lod_scene(kRedZ, "", false), &warnings), 3u);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("test.rib:9: DetailRange without a Detail bound"), std::string::npos)
      << warnings[0];
}

TEST(DetailTest, BoundAroundTheEyeIsClippedToTheNearPlane) {
  // The bound reaches behind the eye: clipped at the near plane it covers far more than the
  // screen, so only the finest representation is made.
  Diagnostics diag;
  BuildResult built = load_text(lod_scene(0.5), diag);
  ASSERT_TRUE(built.ok());
  ASSERT_EQ(built.frames[0]->primitives.size(), 1u);
  EXPECT_EQ(built.frames[0]->primitives[0].attrs->color, Color(0, 0, 1));
}

TEST(DetailTest, MatchingRangesPartitionEverySample) {
  const std::array<double, 4> coarse{0, 0, 600, 1000}, fine{600, 1000, 1e38, 1e38};
  for (double d : {599.0, 600.0, 650.0, 800.0, 999.0, 1000.0}) {
    const DissolveWindow a = detail_window(d, coarse), b = detail_window(d, fine);
    for (int k = 0; k < 9 * 20 * 20; ++k) {
      const int px = k % 20, py = (k / 20) % 20, s = k / 400;
      ASSERT_NE(a.keeps(px, py, s, 9), b.keeps(px, py, s, 9)) << d << " " << px << " " << py;
    }
  }
  // A permutation of every size from 1 to 64: each stratum once.
  for (uint32_t n = 1; n <= 64; ++n) {
    std::vector<int> seen(n, 0);
    for (uint32_t i = 0; i < n; ++i) ++seen[permute_below(i, n, 0x1234567u * n)];
    for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << n;
  }
}

// The 32 "Patch" control point lists of scenes/demo.rib, in order.
std::vector<std::vector<double>> demo_patches() {
  std::ifstream in(std::string(REYES_TEST_SCENES_DIR) + "/demo.rib");
  std::vector<std::vector<double>> out;
  const std::regex patch("Patch \"bicubic\" \"P\" \\[([^\\]]*)\\]");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, patch)) continue;
    std::istringstream nums(m[1].str());
    out.emplace_back();
    for (double v; nums >> v;) out.back().push_back(v);
  }
  return out;
}

TEST(TeapotTest, PatchesAreDemoRibs) {
  const auto demo = demo_patches();
  const auto tea = teapot_patches();
  ASSERT_EQ(demo.size(), 32u);
  ASSERT_EQ(tea.size(), 32u);
  for (size_t p = 0; p < 32; ++p) {
    ASSERT_EQ(demo[p].size(), 48u);
    for (int k = 0; k < 16; ++k)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(tea[p][k][c], demo[p][k * 3 + c], 1e-9) << p;
  }
}

// Side view, orthographic, 50 pixels a unit: raster x = 50 (x + 4), raster y = 50 (3.5 - z).
std::string side_view(const std::string& teapot, const std::string& before = "") {
  return "Format 400 200 1\nProjection \"orthographic\"\nScreenWindow -4 4 -2 2\n"
         "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nWorldBegin\nSurface \"constant\"\n" +
         before + "Translate 0 -1.5 10\nRotate -90 1 0 0\n" + teapot + "WorldEnd\n";
}

TEST(TeapotTest, RendersTheDemoPatchesInPlaceOfGeometryTeapot) {
  std::string patches = "Basis \"bezier\" 3 \"bezier\" 3\n";
  std::ifstream in(std::string(REYES_TEST_SCENES_DIR) + "/demo.rib");
  for (std::string line; std::getline(in, line);)
    if (line.find("Patch \"bicubic\"") != std::string::npos) patches += line + "\n";
  const auto built = render_text(side_view("Geometry \"teapot\"\n"));
  EXPECT_EQ(built.built.frames[0]->primitives.size(), 32u);
  const FrameImage tea = built.frame.image;
  const FrameImage demo = render_text(side_view(patches)).frame.image;
  EXPECT_EQ(tea.rgba(), demo.rgba());
  // The current Basis does not change the built-in data (they are Bezier points).
  const FrameImage bspline =
      render_text(side_view("Geometry \"teapot\"\n", "Basis \"b-spline\" 1 \"b-spline\" 1\n"))
          .frame.image;
  EXPECT_EQ(tea.rgba(), bspline.rgba());
}

TEST(TeapotTest, SilhouetteHasTheTeapotsExtentAndOrientation) {
  const FrameImage im = render_text(side_view("Geometry \"teapot\"\n")).frame.image;
  int x0 = 400, x1 = -1, y0 = 200, y1 = -1;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 400; ++x)
      if (pixel(im, x, y, 3) > 0.0f)
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  // x from -3 (handle) to 3.434 (spout), z from 0 to 3.15 (the knob): the pixels the edges
  // fall in.
  EXPECT_NEAR(x0, std::floor(50.0 * (-3 + 4)), 1.0);
  EXPECT_NEAR(x1, std::floor(50.0 * (3.434 + 4)), 1.0);
  EXPECT_NEAR(y0, std::floor(50.0 * (3.5 - 3.15)), 1.0);
  EXPECT_NEAR(y1, std::ceil(50.0 * 3.5) - 1, 1.0);
  // z up, the handle at -x (its outer point at z 1.8) and the spout at +x (its tip at z 2.47):
  // the mean row of the outermost columns.
  auto mean_row = [&](int x) {
    double sum = 0, n = 0;
    for (int y = 0; y < 200; ++y)
      if (pixel(im, x, y, 3) > 0.0f) sum += y, n += 1;
    return n > 0 ? sum / n : -1.0;
  };
  EXPECT_NEAR(mean_row(x0), 50.0 * (3.5 - 1.8), 6.0);
  EXPECT_NEAR(mean_row(x1), 50.0 * (3.5 - 2.47), 6.0);
}

// Pixels partly covered: the blur's.
int partial_pixels(const FrameImage& im) {
  int n = 0;
  for (int y = im.rect().y0; y < im.rect().y1; ++y)
    for (int x = im.rect().x0; x < im.rect().x1; ++x) {
      const float a = pixel(im, x, y, 3);
      n += a > 0.0f && a < 1.0f;
    }
  return n;
}

TEST(TeapotTest, MovesUnderAMovingTransform) {
  // Half a unit (25 pixels) along x over the shutter, parallel to the image plane: the
  // orthographic silhouette keeps its area and blurs along x.
  const std::string moving =
      "MotionBegin [0 1]\nTranslate 0 0 0\nTranslate 0.5 0 0\nMotionEnd\nGeometry \"teapot\"\n";
  const FrameImage still = render_text(side_view("Geometry \"teapot\"\n")).frame.image;
  const FrameImage blurred = render_text("Shutter 0 1\n" + side_view(moving)).frame.image;
  EXPECT_NEAR(test::coverage(blurred) / test::coverage(still), 1.0, 0.01);
  EXPECT_GT(partial_pixels(blurred), 5 * partial_pixels(still));
  int last = -1;  // the spout's tip reaches 25 pixels further
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 400; ++x)
      if (pixel(blurred, x, y, 3) > 0.0f) last = std::max(last, x);
  EXPECT_NEAR(last, std::floor(50.0 * (3.434 + 0.5 + 4)), 1.0);
}

TEST(TeapotTest, UnknownGeometryWarnsWithLocationAndKnownNames) {
  std::vector<std::string> warnings;
  EXPECT_EQ(primitives_of("WorldBegin\nGeometry \"bunny\"\nWorldEnd\n", &warnings), 0u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("test.rib:2: Geometry \"bunny\" is not supported"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("\"teapot\""), std::string::npos);
}

}  // namespace
}  // namespace reyes
