// RiPoints: disks of known size cover their analytic area, each point's variables reach its
// own disk, batches split at point boundaries, and many points stay cheap and deterministic.
#include "common/geometry/points.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "tests/shader_scene.h"
#include "tests/test_util.h"

namespace reyes {
namespace {

using test::coverage;

using test::pixel;
using test::render_text;

// 1 scene unit = 1 pixel, camera looking down +z.
const char* kOrtho200 =
    "Format 200 200 1\nProjection \"orthographic\"\nScreenWindow -100 100 -100 100\n"
    "PixelSamples 4 4\nPixelFilter \"box\" 1 1\n";

// A 7 x 7 lattice of points 26 pixels apart, off the pixel grid by a fraction.
std::string lattice(int n = 7) {
  std::ostringstream s;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) s << (i - 3) * 26 + 0.37 << " " << (j - 3) * 26 - 0.21 << " 0 ";
  return s.str();
}

TEST(Points, DisksOfConstantWidthCoverNPiRSquared) {
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\nPoints \"P\" [" +
                    lattice() + "] \"constantwidth\" [14]\nWorldEnd\n";
  auto out = render_text(rib);
  const double expect = 49 * kPi * 7.0 * 7.0;
  const double got = coverage(out.frame.image);
  std::printf("49 disks of diameter 14: coverage %.1f, analytic %.1f (error %.3f%%)\n", got, expect,
              100.0 * (got / expect - 1.0));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 100, 100, 3), 1.0f);  // the centre point's middle
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 113, 100, 3), 0.0f);  // between two points
}

TEST(Points, VaryingWidthsCoverTheirOwnAreas) {
  std::ostringstream widths;
  double expect = 0;
  for (int k = 0; k < 49; ++k) {
    const double w = 4.0 + 0.4 * k;  // 4 .. 23.2 pixels
    widths << w << " ";
    expect += kPi * 0.25 * w * w;
  }
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\nPoints \"P\" [" +
                    lattice() + "] \"width\" [" + widths.str() + "]\nWorldEnd\n";
  auto out = render_text(rib);
  const double got = coverage(out.frame.image);
  std::printf("49 disks of widths 4..23: coverage %.1f, analytic %.1f (error %.3f%%)\n", got,
              expect, 100.0 * (got / expect - 1.0));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
}

TEST(Points, PerspectiveDisksProjectToCircles) {
  // fov 90 on 200 pixels: 100 pixels per unit at depth 1. A disk of width w at depth z faces
  // the image plane, so it projects to a circle of radius 50 w / z wherever it is.
  std::string rib =
      "Format 200 200 1\nProjection \"perspective\" \"fov\" 90\nPixelSamples 4 4\n"
      "PixelFilter \"box\" 1 1\nWorldBegin\nSurface \"constant\"\n"
      "Points \"P\" [0 0 10  6 5 10  -7 -6 14  5 -6 20] \"width\" [3 2 4 6]\nWorldEnd\n";
  auto out = render_text(rib);
  double expect = 0;
  for (auto [w, z] : {std::pair{3.0, 10.0}, {2.0, 10.0}, {4.0, 14.0}, {6.0, 20.0}}) {
    const double r = 50.0 * w / z;
    expect += kPi * r * r;
  }
  const double got = coverage(out.frame.image);
  std::printf("4 perspective disks: coverage %.1f, analytic %.1f (error %.3f%%)\n", got, expect,
              100.0 * (got / expect - 1.0));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
}

TEST(Points, DisksFaceTheCameraWhateverTheOrientation) {
  // One-sided, mirrored or reversed: a disk always faces the eye, so none is culled.
  for (const char* pre : {"", "Sides 1\n", "Sides 1\nReverseOrientation\n",
                          "Sides 1\nScale 1 1 -1\n", "Sides 1\nRotate 180 0 1 0\n"}) {
    std::string rib = std::string(kOrtho200) +
                      "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\n" + pre +
                      "Points \"P\" [" + lattice() + "] \"constantwidth\" [14]\nWorldEnd\n";
    auto out = render_text(rib);
    EXPECT_NEAR(coverage(out.frame.image) / (49 * kPi * 49.0), 1.0, 0.01) << pre;
  }
}

TEST(Points, DisksWithNormalsLieAcrossThem) {
  // Orthographic view down +z: a disk of radius r whose unit normal is n covers pi r^2 |n.z|
  // (far enough from the eye that no tilted disk reaches behind it).
  std::ostringstream normals;
  double expect = 0;
  for (int k = 0; k < 49; ++k) {
    const double tilt = kPi / 180.0 * (k * 1.7);  // 0 .. 82 degrees from the view axis
    const double ax = std::cos(0.3 * k), ay = std::sin(0.3 * k);  // about various axes
    normals << ay * std::sin(tilt) << " " << -ax * std::sin(tilt) << " " << -std::cos(tilt) << " ";
    expect += kPi * 49.0 * std::cos(tilt);
  }
  const std::string points = "Points \"P\" [" + lattice() + "] \"constantwidth\" [14] ";
  auto out = render_text(std::string(kOrtho200) + "WorldBegin\nSurface \"constant\"\n" +
                         "Translate 0 0 20\n" + points + "\"varying normal N\" [" + normals.str() +
                         "]\nWorldEnd\n");
  const double got = coverage(out.frame.image);
  std::printf("49 tilted disks of diameter 14: coverage %.1f, analytic %.1f (error %.3f%%)\n", got,
              expect, 100.0 * (got / expect - 1.0));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
  // One N for all, 60 degrees from the view: half the area.
  auto half = render_text(std::string(kOrtho200) + "WorldBegin\nSurface \"constant\"\n" +
                          "Translate 0 0 20\n" + points +
                          "\"constant normal N\" [0 0.8660254 -0.5]\nWorldEnd\n");
  EXPECT_NEAR(coverage(half.frame.image) / (49 * kPi * 49.0), 0.5, 0.01);
  // Facing away from the eye, one-sided: culled; two-sided: seen.
  for (const char* sides : {"Sides 1\n", "Sides 2\n"}) {
    auto away =
        render_text(std::string(kOrtho200) + "WorldBegin\nSurface \"constant\"\n" + sides +
                    "Translate 0 0 20\n" + points + "\"constant normal N\" [0 0 1]\nWorldEnd\n");
    EXPECT_NEAR(coverage(away.frame.image) / (49 * kPi * 49.0), sides[6] == '1' ? 0.0 : 1.0, 0.01)
        << sides;
  }
}

TEST(Points, EachPointsColourReachesItsDisk) {
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\n"
                    "Points \"P\" [-50 -50 0  50 -50 0  -50 50 0  50 50 0] \"constantwidth\" [30]"
                    " \"Cs\" [1 0 0  0 1 0  0 0 1  1 1 0]\nWorldEnd\n";
  auto out = render_text(rib);
  const auto& im = out.frame.image;
  // Raster y runs down: camera y = -50 is row 150.
  const int at[4][2] = {{50, 150}, {150, 150}, {50, 50}, {150, 50}};
  const float want[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) {
      // Every sample of the disk: the colour is constant over the point.
      for (int d : {-10, 0, 10})
        EXPECT_FLOAT_EQ(pixel(im, at[k][0] + d, at[k][1], c), want[k][c]) << "point " << k;
    }
}

TEST(Points, EveryClassIsPerPointButConstant) {
  // uniform and vertex colours are per point; a constant one is the same for all.
  for (const char* cls : {"uniform", "vertex", "varying", "facevarying"}) {
    std::string rib = std::string(kOrtho200) +
                      "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\n" +
                      "Points \"P\" [-50 0 0  50 0 0] \"constantwidth\" [30] \"" + cls +
                      " color Cs\" [1 0 0  0 0 1]\nWorldEnd\n";
    auto out = render_text(rib);
    EXPECT_FLOAT_EQ(pixel(out.frame.image, 50, 100, 0), 1.0f) << cls;
    EXPECT_FLOAT_EQ(pixel(out.frame.image, 150, 100, 2), 1.0f) << cls;
    EXPECT_FLOAT_EQ(pixel(out.frame.image, 150, 100, 0), 0.0f) << cls;
  }
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nSurface \"constant\"\nTranslate 0 0 5\n"
                    "Points \"P\" [-50 0 0  50 0 0] \"constantwidth\" [30] \"constant color Cs\" "
                    "[0 1 0]\nWorldEnd\n";
  auto out = render_text(rib);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 50, 100, 1), 1.0f);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 150, 100, 1), 1.0f);
}

TEST(Points, ShadersSeeEachDisksOwnUnitSquare) {
  // Ci = (u, v, 0): u runs left to right across each disk, v top to bottom, 0..1 over its
  // diameter (80 pixels here), the same for every point.
  test::ShaderScene scene;
  scene.write("showuv.sl", "surface showuv() { Oi = 1; Ci = color(u, v, 0); }\n");
  int width = 0;
  auto px =
      scene.render(std::string(kOrtho200) +
                       "WorldBegin\nSurface \"showuv\"\nShadingInterpolation \"smooth\"\n"
                       "Translate 0 0 5\nPoints \"P\" [-50 0 0  50 0 0] \"constantwidth\" [80]\n"
                       "WorldEnd\n",
                   {}, &width);
  ASSERT_EQ(width, 200);
  auto at = [&](int x, int y, int c) { return px[(size_t(y) * 200 + x) * 4 + c]; };
  for (int centre : {50, 150}) {
    // Pixel (x, y) centre is (x + 0.5, y + 0.5); the disk's square starts at centre - 40.
    for (auto [x, y] : {std::pair{centre - 30, 100}, {centre + 20, 80}, {centre, 125}}) {
      EXPECT_NEAR(at(x, y, 0), (x + 0.5 - (centre - 40)) / 80.0, 2e-3) << x << "," << y;
      EXPECT_NEAR(at(x, y, 1), (y + 0.5 - 60) / 80.0, 2e-3) << x << "," << y;
    }
  }
  EXPECT_FLOAT_EQ(at(50 + 30, 100 - 30, 3), 0.0f);  // inside the square, outside the disk
}

TEST(Points, BatchesSplitAtPointBoundariesWithTightBounds) {
  std::vector<Vec3> P;
  std::vector<float> r;
  for (int k = 0; k < 1000; ++k) {
    P.push_back(Vec3(std::sin(k * 1.7f) * 50, std::cos(k * 2.3f) * 40, 10 + (k % 7)));
    r.push_back(0.5f + 0.01f * (k % 13));
  }
  PointsShape shape(P, r);
  // Every halving partitions the points: the halves' counts add up, depth after depth.
  std::vector<ParamRange> ranges = {ParamRange{}};
  for (int depth = 0; depth < 12; ++depth) {
    std::vector<ParamRange> next;
    for (const ParamRange& q : ranges) {
      ParamRange a = q, b = q;
      a.u1 = b.u0 = 0.5 * (q.u0 + q.u1);
      const size_t n = batch_first(q.u1, 1000) - batch_first(q.u0, 1000);
      const size_t na = batch_first(a.u1, 1000) - batch_first(a.u0, 1000);
      const size_t nb = batch_first(b.u1, 1000) - batch_first(b.u0, 1000);
      ASSERT_EQ(na + nb, n);
      next.push_back(a);
      next.push_back(b);
    }
    ranges = next;
  }
  // bound() is the union of the range's disks, whatever the range.
  for (auto [u0, u1] : {std::pair{0.0, 1.0}, {0.1234, 0.5678}, {0.5, 0.501}, {0.999, 1.0}}) {
    ParamRange q;
    q.u0 = u0, q.u1 = u1;
    Box3 want;
    for (size_t k = batch_first(u0, 1000); k < batch_first(u1, 1000); ++k) {
      want.extend(DVec3(P[k]) - DVec3(r[k], r[k], 0));
      want.extend(DVec3(P[k]) + DVec3(r[k], r[k], 0));
    }
    const Box3 got = shape.bound(q);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(got.lo[a], want.lo[a], 1e-4) << u0;
      EXPECT_NEAR(got.hi[a], want.hi[a], 1e-4) << u0;
      EXPECT_LE(got.lo[a], want.lo[a]);
      EXPECT_GE(got.hi[a], want.hi[a]);
    }
  }
  ParamRange none;
  none.u0 = 0.5, none.u1 = 0.5004;  // between two slot centres
  EXPECT_TRUE(shape.bound(none).empty());
}

TEST(Points, SplitOrderKeepsHalvesApart) {
  // Points on a line in random order: after ordering, the first half of the range holds the
  // lower half of the line.
  std::vector<DVec3> P;
  for (int k = 0; k < 100; ++k) P.push_back(DVec3((k * 37) % 100, 0.5 * (k % 3), 0));
  const auto order = batch_split_order(P);
  for (size_t k = 0; k < 50; ++k) EXPECT_LT(P[order[k]].x, 50) << k;
  for (size_t k = 50; k < 100; ++k) EXPECT_GE(P[order[k]].x, 50) << k;
}

// A spray of n points over a perspective view, from a fixed pseudo-random sequence.
std::string spray(int n, int format = 320) {
  std::ostringstream s;
  s << "Format " << format << " " << format * 3 / 4
    << " 1\nProjection \"perspective\" \"fov\" 50\nPixelSamples 3 3\nWorldBegin\n"
       "Surface \"constant\"\nPoints \"P\" [";
  uint32_t h = 12345;
  auto next = [&] {
    h = h * 1664525u + 1013904223u;
    return (h >> 8) / double(1 << 24);
  };
  std::ostringstream cs;
  for (int k = 0; k < n; ++k) {
    const double z = 5 + 10 * next();
    s << (next() - 0.5) * z << " " << (next() - 0.5) * z * 0.75 << " " << z << " ";
    cs << next() << " " << next() << " " << next() << " ";
  }
  s << "] \"constantwidth\" [0.03] \"Cs\" [" << cs.str() << "]\nWorldEnd\n";
  return s.str();
}

TEST(Points, SameBytesAtBucketSize8And32) {
  const std::string rib = spray(3000, 160);
  std::vector<float> ref;
  for (int bucket : {8, 32, 13}) {
    RenderSettings s;
    s.bucket_size = bucket;
    auto out = render_text(rib, s);
    if (ref.empty()) {
      ref = out.frame.image.rgba();
      EXPECT_GT(coverage(out.frame.image), 50.0);
      continue;
    }
    ASSERT_EQ(out.frame.image.rgba().size(), ref.size());
    EXPECT_EQ(std::memcmp(out.frame.image.rgba().data(), ref.data(), ref.size() * sizeof(float)), 0)
        << "bucket " << bucket;
  }
}

TEST(Points, GridSizeDoesNotChangeTheImage) {
  // Each point is its own micropolygon: batches of 2 or of 128 points give the same bytes.
  const std::string rib = spray(2000, 160);
  auto a = render_text(rib);
  auto b = render_text("Option \"limits\" \"gridsize\" [3]\n" + rib);
  EXPECT_EQ(a.frame.image.rgba(), b.frame.image.rgba());
}

TEST(Points, HundredThousandPointsRenderQuickly) {
  const std::string rib = spray(100000, 640);
  const auto t0 = std::chrono::steady_clock::now();
  auto out = render_text(rib);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("100000 points at 640 x 480: %.2f s (parse and render), %.2f s render, %llu grids\n",
              s, out.frame.seconds, static_cast<unsigned long long>(out.frame.stats.grids));
  EXPECT_GT(coverage(out.frame.image), 1000.0);
}

TEST(Points, CloudAroundTheCameraNeedsNoEyeSplits) {
  // Points on every side of the eye, some behind it and some between it and the near plane.
  std::ostringstream p;
  for (int k = 0; k < 400; ++k) {
    const double a = k * 0.7, z = -3 + 0.02 * k;
    p << std::cos(a) * 2 << " " << std::sin(a) * 1.5 << " " << z << " ";
  }
  std::string rib =
      "Format 120 90 1\nProjection \"perspective\" \"fov\" 60\nClipping 0.5 100\nWorldBegin\n"
      "Surface \"constant\"\nPoints \"P\" [" +
      p.str() + "] \"constantwidth\" [0.2]\nWorldEnd\n";
  auto out = render_text(rib);
  for (const auto& w : out.warnings) EXPECT_EQ(w.find("eyesplits"), std::string::npos) << w;
  EXPECT_EQ(out.frame.stats.eye_culled, 0u);
  EXPECT_GT(coverage(out.frame.image), 10.0);
}

TEST(Points, MovingPointsBlurAndKeepTheirArea) {
  std::string rib = std::string(kOrtho200) +
                    "PixelSamples 8 8\nShutter 0 1\nWorldBegin\nSurface \"constant\"\n"
                    "Translate 0 0 5\nMotionBegin [0 1]\n"
                    "Points \"P\" [-40 0 0  0 50 0] \"constantwidth\" [20]\n"
                    "Points \"P\" [40 0 0  0 50 0] \"constantwidth\" [20]\nMotionEnd\nWorldEnd\n";
  auto out = render_text(rib);
  const double expect = 2 * kPi * 100;
  EXPECT_NEAR(coverage(out.frame.image) / expect, 1.0, 0.02);
  // The moving point sweeps 80 pixels: mid-sweep a pixel is covered about 20 / 80 of the time.
  EXPECT_NEAR(pixel(out.frame.image, 100, 100, 3), 0.25, 0.08);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 100, 50, 3), 1.0f);  // the still one
}

TEST(Points, WrongWidthCountIsAnErrorNamingFileAndLine) {
  Diagnostics diag;
  auto r = test::load_text(
      "WorldBegin\nSurface \"constant\"\nPoints \"P\" [0 0 1  1 0 1  2 0 1] \"width\" [1 2]\n"
      "WorldEnd\n",
      diag);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("test.rib:3"), std::string::npos) << r.errors[0];
  EXPECT_NE(r.errors[0].find("\"width\" has 2 values"), std::string::npos) << r.errors[0];
  auto neg =
      test::load_text("WorldBegin\nPoints \"P\" [0 0 1  1 0 1] \"width\" [1 -2]\nWorldEnd\n", diag);
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.errors[0].find("test.rib:2"), std::string::npos) << neg.errors[0];
  auto badp = test::load_text("WorldBegin\nPoints \"P\" [0 0 1  1 0]\nWorldEnd\n", diag);
  ASSERT_FALSE(badp.ok());
  EXPECT_NE(badp.errors[0].find("test.rib:2"), std::string::npos) << badp.errors[0];
}

}  // namespace
}  // namespace reyes
