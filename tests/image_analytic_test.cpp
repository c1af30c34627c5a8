// Analytic image tests: known coverage, known shading, exact compositing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/reyes/pixel_filter.h"
#include "tests/test_util.h"

namespace reyes {
namespace {

using test::pixel;
using test::render_text;

// 1 scene unit = 1 pixel, camera looking down +z.
const char* kOrtho200 =
    "Format 200 200 1\nProjection \"orthographic\"\nScreenWindow -100 100 -100 100\n";

TEST(AnalyticImage, ConstantDiskCoverageIsPiRSquared) {
  const double r = 60.0;
  std::string rib = std::string(kOrtho200) +
                    "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nWorldBegin\nSurface \"constant\"\n"
                    "Translate 0.3 -0.2 5\nDisk 0 60 360\nWorldEnd\n";
  auto out = render_text(rib);
  double coverage = 0, red = 0;
  const auto& im = out.frame.image;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      coverage += pixel(im, x, y, 3);
      red += pixel(im, x, y, 0);
    }
  const double expect = M_PI * r * r;
  EXPECT_NEAR(coverage / expect, 1.0, 1e-3) << coverage << " vs " << expect;
  EXPECT_NEAR(red / expect, 1.0, 1e-3);
  EXPECT_FLOAT_EQ(pixel(im, 100, 100, 0), 1.0f);  // inside: exactly Cs
  EXPECT_FLOAT_EQ(pixel(im, 5, 5, 3), 0.0f);      // outside: nothing
}

TEST(AnalyticImage, CoverageHoldsForEveryFilter) {
  for (const char* f : {"\"gaussian\" 2 2", "\"triangle\" 2 2", "\"catmull-rom\" 4 4",
                        "\"sinc\" 4 4", "\"mitchell\" 4 4"}) {
    std::string rib =
        std::string(kOrtho200) + "PixelSamples 4 4\nPixelFilter " + f +
        "\nWorldBegin\nSurface \"constant\"\nTranslate 0 0 5\nDisk 0 50 360\nWorldEnd\n";
    auto out = render_text(rib);
    double coverage = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) coverage += pixel(out.frame.image, x, y, 3);
    EXPECT_NEAR(coverage / (M_PI * 2500), 1.0, 5e-3) << f;
  }
}

TEST(AnalyticImage, MatteSphereFollowsLambert) {
  // Light arrives along (-1,-1,2)/sqrt(6), so L = (1,1,-2)/sqrt(6); Kd = 1, no ambient.
  std::string rib =
      std::string(kOrtho200) +
      "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nWorldBegin\n"
      "LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [-1 -1 2]\n"
      "Surface \"matte\" \"Ka\" 0 \"Kd\" 1\nTranslate 0 0 200\nSphere 90 -90 90 360\nWorldEnd\n";
  auto out = render_text(rib);
  const Vec3 L = glm::normalize(Vec3(1, 1, -2));
  int checked = 0;
  for (int y = 20; y < 180; y += 9)
    for (int x = 20; x < 180; x += 9) {
      // Pixel centre in camera space (raster y grows downward).
      double cx = x + 0.5 - 100, cy = 100 - (y + 0.5);
      double rr = cx * cx + cy * cy;
      if (rr > 80.0 * 80.0) continue;  // keep away from the silhouette
      Vec3 N(cx / 90, cy / 90, -std::sqrt(90.0 * 90 - rr) / 90);
      double expect = glm::dot(N, L);
      if (expect < 0.1) continue;  // and from the terminator
      double got = pixel(out.frame.image, x, y, 0);
      EXPECT_NEAR(got / expect, 1.0, 5e-3) << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

TEST(AnalyticImage, ThreeHalfOpaqueLayersCompositeExactly) {
  std::string rib =
      std::string(kOrtho200) +
      "PixelSamples 2 2\nPixelFilter \"box\" 1 1\nWorldBegin\nSurface \"constant\"\n"
      "Opacity 0.5 0.5 0.5\n"
      "Color 0 0 1\nPolygon \"P\" [-50 -50 3  50 -50 3  50 50 3  -50 50 3]\n"
      "Color 1 0 0\nPolygon \"P\" [-50 -50 1  50 -50 1  50 50 1  -50 50 1]\n"
      "Color 0 1 0\nPolygon \"P\" [-50 -50 2  50 -50 2  50 50 2  -50 50 2]\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_TRUE(out.frame.stats.used_fragments);
  for (int y = 60; y < 140; y += 7)
    for (int x = 60; x < 140; x += 7) {
      EXPECT_EQ(pixel(out.frame.image, x, y, 0), 0.5f);
      EXPECT_EQ(pixel(out.frame.image, x, y, 1), 0.25f);
      EXPECT_EQ(pixel(out.frame.image, x, y, 2), 0.125f);
      EXPECT_EQ(pixel(out.frame.image, x, y, 3), 0.875f);
    }
}

TEST(AnalyticImage, OpaqueScenesSkipTheABuffer) {
  std::string rib =
      std::string(kOrtho200) +
      "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\nSphere 40 -40 40 360\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_FALSE(out.frame.stats.used_fragments);
  EXPECT_GT(out.frame.stats.sample_hits, 0u);
}

TEST(AnalyticImage, MatteObjectsHoldOut) {
  std::string rib = std::string(kOrtho200) +
                    "PixelFilter \"box\" 1 1\nWorldBegin\nSurface \"constant\"\n"
                    "Polygon \"P\" [-80 -80 5  80 -80 5  80 80 5  -80 80 5]\n"
                    "Matte 1\nPolygon \"P\" [-20 -20 2  20 -20 2  20 20 2  -20 20 2]\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_EQ(pixel(out.frame.image, 100, 100, 0), 0.0f);
  EXPECT_EQ(pixel(out.frame.image, 100, 100, 3), 0.0f);
  EXPECT_EQ(pixel(out.frame.image, 40, 40, 3), 1.0f);
}

TEST(AnalyticImage, ClippingPlanesCutDepth) {
  std::string rib = std::string(kOrtho200) +
                    "Clipping 1 4\nWorldBegin\nSurface \"constant\"\n"
                    "Polygon \"P\" [-80 -80 5  80 -80 5  80 80 5  -80 80 5]\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_EQ(pixel(out.frame.image, 100, 100, 3), 0.0f);
}

TEST(AnalyticImage, SidesOneCullsBackFaces) {
  // The sphere's normals point outward; seen from inside, Sides 1 shows nothing.
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nSurface \"constant\"\nSides 1\nTranslate 0 0 100\nSphere 40 -40 "
                    "40 360\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 100, 100, 3), 1.0f);  // front half is seen
  std::string inside = std::string(kOrtho200) +
                       "WorldBegin\nSurface \"constant\"\nSides 1\nReverseOrientation\n"
                       "Translate 0 0 100\nSphere 40 -40 40 360\nWorldEnd\n";
  auto in = render_text(inside);
  EXPECT_FLOAT_EQ(pixel(in.frame.image, 100, 100, 3), 1.0f);  // now the far half faces us
  std::string hemi = std::string(kOrtho200) +
                     "WorldBegin\nSurface \"constant\"\nSides 1\nTranslate 0 0 100\n"
                     "Sphere 40 0 40 360\nWorldEnd\n";
  auto h = render_text(hemi);
  // A hemisphere opening toward the camera shows only its inside: culled with Sides 1.
  EXPECT_FLOAT_EQ(pixel(h.frame.image, 100, 100, 3), 0.0f);
}

TEST(AnalyticImage, OnePixelImageWithGridsizeOneStillCovers) {
  // A whole sphere smaller than a pixel must not collapse into one degenerate micropolygon.
  auto out = render_text(
      "Format 1 1 1\nPixelSamples 1 1\nPixelFilter \"box\" 0 0\n"
      "Option \"limits\" \"gridsize\" 1\nWorldBegin\nSurface \"constant\"\n"
      "Translate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n");
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 0, 0, 3), 1.0f);
}

// The array form the resolve uses (a table for the gaussian) against the one-value form,
// over every filter's support and beyond it.
// A frame keeps its pixels' depths only for a display that writes them; the depths it keeps
// are the disk's.
TEST(AnalyticImage, FrameKeepsDepthOnlyForADisplayThatWritesIt) {
  const std::string world = "WorldBegin\nTranslate 0 0 5\nDisk 0 60 360\nWorldEnd\n";
  for (const char* display : {"rgba", "rgbaz", "z"}) {
    const std::string rib =
        std::string(kOrtho200) + "Display \"out.tif\" \"file\" \"" + display + "\"\n" + world;
    Diagnostics diag;
    BuildResult built = test::load_text(rib, diag);
    ASSERT_TRUE(built.ok() && !built.frames.empty());
    const FrameResult frame = render_frame(*built.frames[0], RenderSettings{});
    const std::vector<float>& z = frame.image.z();
    if (std::string(display) == "rgba") {
      EXPECT_TRUE(z.empty());
      continue;
    }
    ASSERT_EQ(z.size(), 200u * 200u) << display;
    EXPECT_FLOAT_EQ(z[100 * 200 + 100], 5.0f) << display;
    EXPECT_EQ(z[0], std::numeric_limits<float>::infinity()) << display;
  }
}

TEST(PixelFilter, ArrayWeightsMatchTheOneValueForm) {
  for (FilterKind kind : {FilterKind::Box, FilterKind::Triangle, FilterKind::Gaussian,
                          FilterKind::CatmullRom, FilterKind::Sinc, FilterKind::Mitchell})
    for (float width : {1.0f, 2.0f, 3.5f}) {
      std::vector<float> d;
      for (int k = -4000; k <= 4000; ++k) d.push_back(k * width / 4000.0f);
      std::vector<float> w(d.size());
      filter_weights_1d(kind, width, d.data(), w.data(), d.size());
      for (size_t i = 0; i < d.size(); ++i)
        ASSERT_NEAR(w[i], filter_weight_1d(kind, d[i], width), 1e-6)
            << "filter " << static_cast<int>(kind) << " width " << width << " d " << d[i];
    }
}

}  // namespace
}  // namespace reyes
