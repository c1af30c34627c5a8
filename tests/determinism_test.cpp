// The same bytes for any bucket size and any thread count.
#include <gtest/gtest.h>

#include <cstring>

#include "tests/test_util.h"

namespace reyes {
namespace {

const char* kScene = R"(
Format 160 120 1
PixelSamples 3 3
PixelFilter "catmull-rom" 3 3
Projection "perspective" "fov" 40
Translate 0 -0.5 8
Rotate -110 1 0 0
WorldBegin
  LightSource "ambientlight" 1 "intensity" 0.1
  LightSource "pointlight" 2 "from" [3 -4 6] "intensity" 40
  Surface "plastic"
  Color 0.8 0.4 0.2
  Sphere 1 -1 1 360
  AttributeBegin
    Translate 1.8 0 0
    Opacity 0.5 0.6 0.7
    Surface "matte"
    Cylinder 0.6 -1 1 360
  AttributeEnd
  AttributeBegin
    Translate -1.7 0.5 -0.5
    Basis "catmull-rom" 1 "catmull-rom" 1
    PatchMesh "bicubic" 4 "nonperiodic" 4 "nonperiodic" "P" [
      -1 -1 0  -0.3 -1 0.5  0.3 -1 -0.5  1 -1 0
      -1 -0.3 0.5  -0.3 -0.3 1  0.3 -0.3 0  1 -0.3 0.5
      -1 0.3 0  -0.3 0.3 0  0.3 0.3 1  1 0.3 0
      -1 1 0  -0.3 1 0.5  0.3 1 -0.5  1 1 0 ]
  AttributeEnd
  Polygon "P" [-6 -6 -1  6 -6 -1  6 6 -1  -6 6 -1] "Cs" [1 0 0  0 1 0  0 0 1  1 1 1]
WorldEnd
)";

TEST(Determinism, SameBytesForAnyBucketSizeAndThreadCount) {
  std::vector<float> reference;
  for (int threads : {1, 2})
    for (int bucket : {16, 32, 64, 7}) {
      RenderSettings s;
      s.threads = threads;
      s.bucket_size = bucket;
      auto out = test::render_text(kScene, s);
      const auto& px = out.frame.image.rgba();
      if (reference.empty()) {
        reference = px;
        double sum = 0;
        for (float v : px) sum += v;
        ASSERT_GT(sum, 100.0);  // the scene is not empty
        continue;
      }
      ASSERT_EQ(px.size(), reference.size());
      size_t first = px.size(), count = 0;
      for (size_t i = 0; i < px.size(); ++i)
        if (std::memcmp(&px[i], &reference[i], sizeof(float)) != 0) {
          if (first == px.size()) first = i;
          ++count;
        }
      EXPECT_EQ(count, 0u) << "threads " << threads << " bucket " << bucket << ": first at pixel "
                           << (first / 4) % 160 << "," << (first / 4) / 160 << " channel "
                           << first % 4 << ": " << (first < px.size() ? px[first] : 0) << " vs "
                           << (first < px.size() ? reference[first] : 0);
    }
}

// Occlusion culling skips only pieces and micropolygons every sample in their reach already
// hides: the bytes (colour and depth) are those of splitting, dicing and sampling everything,
// opaque or not (the cylinder is half transparent: the A-buffer's cull depth), moving and
// through a lens.
TEST(Determinism, OcclusionCullingChangesNoByte) {
  std::string moving = kScene;
  const std::string sphere = "  Sphere 1 -1 1 360";
  moving.replace(
      moving.find(sphere), sphere.size(),
      "  MotionBegin [0 1]\n  Translate 0 0 0\n  Translate 0.6 0 0.3\n  MotionEnd\n" + sphere);
  // Two planes crossing at a shallow angle, each in front over half the frame: a piece is
  // hidden only where the other is nearer everywhere it reaches.
  const std::string crossing =
      "Format 96 96 1\nPixelSamples 3 3\nProjection \"perspective\" \"fov\" 40\n"
      "WorldBegin\nSurface \"constant\"\nColor 1 0 0\n"
      "Polygon \"P\" [-3 -3 5  3 -3 5  3 3 5  -3 3 5]\nColor 0 0 1\n"
      "Polygon \"P\" [-3 -3 4.8  3 -3 5.2  3 3 5.2  -3 3 4.8]\nWorldEnd\n";
  for (const std::string& rib :
       {std::string(kScene), "Shutter 0 1\nDepthOfField 4 0.5 7\n" + moving, crossing}) {
    for (int bucket : {16, 7}) {
      RenderSettings on, off;
      on.threads = off.threads = 2;
      on.bucket_size = off.bucket_size = bucket;
      off.cull_hidden = false;
      auto a = test::render_text(rib, on), b = test::render_text(rib, off);
      EXPECT_GT(a.frame.stats.pieces_hidden, 0u) << "bucket " << bucket;
      EXPECT_EQ(b.frame.stats.pieces_hidden, 0u);
      EXPECT_EQ(b.frame.stats.micropolygons_hidden, 0u);
      // Still frames: micropolygons are culled one by one too (a sphere's far side; where
      // the planes cross). Moving ones and those seen through a lens are not.
      if (rib.find("MotionBegin") == std::string::npos)
        EXPECT_GT(a.frame.stats.micropolygons_hidden, 0u) << "bucket " << bucket;
      EXPECT_LT(a.frame.stats.micropolygons_sampled, b.frame.stats.micropolygons_sampled);
      EXPECT_EQ(a.frame.image.rgba(), b.frame.image.rgba()) << "bucket " << bucket;
      EXPECT_EQ(a.frame.image.z(), b.frame.image.z()) << "bucket " << bucket;
    }
  }
}

TEST(Determinism, RenderingTwiceGivesTheSameBytes) {
  auto a = test::render_text(kScene), b = test::render_text(kScene);
  ASSERT_FALSE(a.frame.image.z().empty());
  EXPECT_EQ(a.frame.image.rgba(), b.frame.image.rgba());
  EXPECT_EQ(a.frame.image.z(), b.frame.image.z());
}

TEST(Determinism, FrameNumberChangesTheSamplePattern) {
  std::string f2 = std::string("FrameBegin 2\n") + kScene + "FrameEnd\n";
  auto a = test::render_text(kScene), b = test::render_text(f2);
  EXPECT_NE(a.frame.image.rgba(), b.frame.image.rgba());
}

}  // namespace
}  // namespace reyes
