// Watertight dicing: pieces that share an edge dice it into the same vertices, whatever their
// split depth and dice rates, so a constant-shaded surface seen through a box filter has no
// partly covered pixel away from its silhouette. Each scene is split into pieces of different
// sizes (a close, oblique view), with a pinhole camera and with depth of field in focus.
#include <gtest/gtest.h>

#include <string>

#include "common/reyes/edge_lattice.h"
#include "tests/shader_scene.h"
#include "tests/test_util.h"

namespace reyes {
namespace {

const std::string kHeader =
    "Format 384 384 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nShadingRate 1\n"
    "Projection \"perspective\" \"fov\" 45\n";

// With depth of field focused at `distance` (small aperture: in focus there, blurred elsewhere).
std::string with_focus(double distance) {
  return "DepthOfField 8 0.1 " + std::to_string(distance) + "\n";
}

std::string scene(const std::string& camera, const std::string& body) {
  return kHeader + camera + "WorldBegin\nSurface \"constant\"\nColor [1 1 1]\n" + body +
         "\nWorldEnd\n";
}

int cracks_in(const std::string& rib, double* cover = nullptr) {
  auto out = test::render_text(rib);
  if (cover) *cover = test::coverage(out.frame.image);
  return test::interior_partial_pixels(out.frame.image);
}

// A disk seen head-on, larger than the frame's middle: before watertight dicing, 48 pixels
// on the lines where its pieces met.
const std::string kDisk = "Translate 0 0 3\nDisk 0 1.1 360\n";
// A sphere close up, turned so that its poles and seam cross the frame.
const std::string kSphere =
    "Translate 0 0 2.6\nRotate 50 1 0 0\nRotate 30 0 1 0\nSphere 1 -1 1 360\n";
// A 4 x 4 bicubic Bezier patch mesh (13 x 13 points), wavy, seen obliquely: its patches dice
// at different rates and split to different depths.
std::string patch_mesh(const std::string& basis = "\"bezier\" 3 \"bezier\" 3") {
  std::string p = "Translate 0 -0.3 2.2\nRotate -55 1 0 0\nBasis " + basis +
                  "\n"
                  "PatchMesh \"bicubic\" 13 \"nonperiodic\" 13 \"nonperiodic\" \"P\" [";
  for (int j = 0; j < 13; ++j)
    for (int i = 0; i < 13; ++i) {
      const double x = -1.5 + 3.0 * i / 12, y = -1.5 + 3.0 * j / 12;
      p += std::to_string(x) + " " + std::to_string(y) + " " +
           std::to_string(0.15 * std::sin(3 * x) * std::cos(2 * y)) + " ";
    }
  return p + "]\n";
}
// A bicubic NURBS surface of 7 x 7 points (four knot spans each way, so sixteen Bezier pieces).
std::string nurbs() {
  std::string p =
      "Translate 0 -0.2 2.3\nRotate -50 1 0 0\n"
      "NuPatch 7 4 [0 0 0 0 0.25 0.5 0.75 1 1 1 1] 0 1 "
      "7 4 [0 0 0 0 0.25 0.5 0.75 1 1 1 1] 0 1 \"Pw\" [";
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 7; ++i) {
      const double x = -1.6 + 3.2 * i / 6, y = -1.6 + 3.2 * j / 6;
      const double w = (i + j) % 3 == 0 ? 1.5 : 1.0;
      p += std::to_string(x * w) + " " + std::to_string(y * w) + " " +
           std::to_string(0.3 * std::sin(2 * x + y) * w) + " " + std::to_string(w) + " ";
    }
  return p + "]\n";
}
// A Catmull-Clark mesh of 5 x 5 quads, bumpy, seen obliquely (its faces are shapes of their own).
std::string subdiv() {
  std::string idx, pts;
  const int n = 6;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1.7 + 3.4 * i / (n - 1), y = -1.7 + 3.4 * j / (n - 1);
      pts += std::to_string(x) + " " + std::to_string(y) + " " +
             std::to_string(((i * 7 + j * 3) % 5) * 0.08) + " ";
    }
  std::string counts;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      idx += std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + n + 1) +
             " " + std::to_string(a + n) + " ";
      counts += "4 ";
    }
  return "Translate 0 -0.2 2.4\nRotate -50 1 0 0\nSubdivisionMesh \"catmull-clark\" [" + counts +
         "] [" + idx + "] [\"interpolateboundary\"] [0 0] [] [] \"P\" [" + pts + "]\n";
}

std::vector<int> lattice_points(const EdgeRef& e, double c, double d, std::vector<bool>* moved) {
  std::vector<EdgePoint> pts;
  edge_points(e, c, d, pts);
  std::vector<int> k;
  for (const EdgePoint& q : pts) {
    k.push_back(q.k);
    if (moved) moved->push_back(q.moved);
  }
  return k;
}

TEST(Watertight, ASideTakesItsEdgesLatticePoints) {
  const EdgeRef e{0.0, 1.0, 4};  // points at 0, 0.25, 0.5, 0.75, 1
  std::vector<bool> moved;
  EXPECT_EQ(lattice_points(e, 0.0, 1.0, &moved), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(moved, std::vector<bool>(5, false));
  EXPECT_EQ(edge_intervals(e, 0.0, 1.0), 4);
  // A part that starts and ends between lattice points: its ends go to the nearer ones.
  moved.clear();
  EXPECT_EQ(lattice_points(e, 0.3, 0.9, &moved), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(moved, (std::vector<bool>{true, false, false, true}));
  EXPECT_EQ(edge_intervals(e, 0.3, 0.9), 3);
  moved.clear();
  EXPECT_EQ(lattice_points(e, 0.3, 0.6, &moved), (std::vector<int>{1, 2}));  // 0.5 is the end's
  EXPECT_EQ(moved, (std::vector<bool>{true, true}));
  EXPECT_EQ(edge_intervals(e, 0.3, 0.6), 1);
  // Within one interval, both ends at one point: the side collapses (still one interval).
  EXPECT_EQ(lattice_points(e, 0.26, 0.3, nullptr), (std::vector<int>{1, 1}));
  EXPECT_EQ(edge_intervals(e, 0.26, 0.3), 1);
  // Split points that are lattice points up to rounding count as lattice points.
  moved.clear();
  const EdgeRef thirds{0.2, 0.5, 3};
  EXPECT_EQ(lattice_points(thirds, lattice_param(thirds, 1), 0.5, &moved),
            (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(moved, std::vector<bool>(3, false));
}

TEST(Watertight, SplitsKeepCountedEdgesAndCutLongOnes) {
  const ParamRange r{0.0, 1.0, 0.0, 1.0};
  PieceEdges e;
  e[kSideV0] = {0.0, 1.0, 10};   // kept: both halves use its lattice
  e[kSideV1] = {0.0, 1.0, 300};  // longer than a grid: cut in two new edges
  e[kSideU0] = {0.0, 1.0, 7};
  e[kSideU1] = {0.0, 1.0, 9};
  PieceEdges lo, hi;
  split_edges(e, r, /*split_u=*/true, 0.5, 256, lo, hi);
  EXPECT_EQ(lo[kSideV0].T, 10);
  EXPECT_EQ(hi[kSideV0].T, 10);
  EXPECT_EQ(lo[kSideV0].b, 1.0);
  EXPECT_EQ(lo[kSideV1].T, 0);  // to be counted again, from the half edge alone
  EXPECT_EQ(lo[kSideV1].b, 0.5);
  EXPECT_EQ(hi[kSideV1].a, 0.5);
  EXPECT_EQ(lo[kSideU0].T, 7);  // the sides the split does not cross stay
  EXPECT_EQ(hi[kSideU1].T, 9);
  // The split line is one new edge of both halves.
  EXPECT_EQ(lo[kSideU1].T, 0);
  EXPECT_EQ(hi[kSideU0].T, 0);
  EXPECT_EQ(lo[kSideU1].a, hi[kSideU0].a);
  EXPECT_EQ(lo[kSideU1].b, hi[kSideU0].b);
}

// No cracks with a pinhole camera nor with depth of field focused at `focus`, and the
// surface covers at least `min_cover` of the frame (so it really is in view).
void expect_watertight(const std::string& body, double focus, double min_cover) {
  double cover = 0;
  EXPECT_EQ(cracks_in(scene("", body), &cover), 0);
  EXPECT_GT(cover, min_cover * 384 * 384);
  EXPECT_EQ(cracks_in(scene(with_focus(focus), body)), 0) << "in focus";
}

TEST(Watertight, DiskHeadOn) { expect_watertight(kDisk, 3.0, 0.5); }
TEST(Watertight, Sphere) { expect_watertight(kSphere, 1.75, 0.3); }
TEST(Watertight, BicubicPatchMesh) { expect_watertight(patch_mesh(), 2.2, 0.3); }
TEST(Watertight, Nurbs) { expect_watertight(nurbs(), 2.3, 0.3); }
TEST(Watertight, SubdivisionSurface) { expect_watertight(subdiv(), 2.4, 0.3); }

// Displaced along the normal by a function of the position (the same at a shared vertex
// whichever piece shades it), so the shared edges stay shared after displacement. The
// surfaces are smooth (a sphere, a B-spline patch mesh): where the normal itself breaks (the
// seams of a Bezier mesh whose patches meet at an angle) displacement opens the seam in
// every renderer.
TEST(Watertight, UnderDisplacement) {
  test::ShaderScene sc;
  sc.write("waves.sl",
           "displacement waves(float amp = 0.06) {\n"
           "  point Po = transform(\"object\", P);\n"
           "  P += amp * sin(9 * xcomp(Po)) * cos(7 * ycomp(Po)) * normalize(N);\n"
           "  N = calculatenormal(P);\n}\n");
  for (const std::string& body : {kSphere, patch_mesh("\"b-spline\" 1 \"b-spline\" 1")}) {
    const std::string rib = scene("",
                                  "Attribute \"displacementbound\" \"sphere\" [0.07]\n"
                                  "Displacement \"waves\"\n" +
                                      body);
    std::optional<FrameResult> fr = sc.render_frame_of(rib);
    ASSERT_TRUE(fr);
    EXPECT_GT(test::coverage(fr->image), 0.3 * 384 * 384);
    EXPECT_EQ(test::interior_partial_pixels(fr->image), 0) << body;
  }
}

// A disk moving sideways by a third of its radius over the shutter: every time sample sees
// it whole (its middle stays covered at every time).
TEST(Watertight, UnderMotionBlur) {
  const std::string rib = kHeader +
                          "Shutter 0 1\nWorldBegin\nSurface \"constant\"\n"
                          "Translate 0 0 3\nMotionBegin [0 1]\nTranslate 0 0 0\n"
                          "Translate 0.35 0.1 0\nMotionEnd\nDisk 0 1.1 360\nWorldEnd\n";
  double cover = 0;
  EXPECT_EQ(cracks_in(rib, &cover), 0);
  EXPECT_GT(cover, 0.5 * 384 * 384);
}

}  // namespace
}  // namespace reyes
