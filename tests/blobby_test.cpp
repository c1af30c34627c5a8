// RiBlobby: the field and its gradient, the polygonized 0.5 iso-surface (closed, on the
// surface, facing out), and silhouettes of known area seen head-on.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "common/geometry/blobby_mesh.h"
#include "tests/shader_scene.h"
#include "tests/test_util.h"

namespace reyes {
namespace {

using test::coverage;

using test::pixel;
using test::render_text;

// The radius of the 0.5 iso-surface of one ellipsoid in its unit space: (1 - r^2)^3 = 1/2.
const double kIsoRadius = std::sqrt(1.0 - std::cbrt(0.5));

// A RIB matrix: scale s, then translate (x, y, z).
std::string matrix(double s, double x = 0, double y = 0, double z = 0, double sz = 0) {
  std::ostringstream m;
  m << s << " 0 0 0  0 " << s << " 0 0  0 0 " << (sz > 0 ? sz : s) << " 0  " << x << " " << y << " "
    << z << " 1 ";
  return m.str();
}

// 1 scene unit = 1 pixel, camera looking down +z.
const char* kOrtho200 =
    "Format 200 200 1\nProjection \"orthographic\"\nScreenWindow -100 100 -100 100\n"
    "PixelSamples 4 4\nPixelFilter \"box\" 1 1\n";

std::string scene(const std::string& blobby, const char* surface = "constant") {
  return std::string(kOrtho200) + "WorldBegin\nSurface \"" + surface + "\"\nTranslate 0 0 300\n" +
         blobby + "\nWorldEnd\n";
}

BlobbyField parse(int nleaf, const std::vector<int>& code, const std::vector<double>& floats) {
  return BlobbyField::parse(nleaf, code, floats, {}, Mat4(1.0), SourceLoc{"t", 1}, "Blobby");
}

std::vector<double> floats_of(const std::string& s) {
  std::istringstream in(s);
  std::vector<double> f;
  for (double x; in >> x;) f.push_back(x);
  return f;
}

TEST(BlobbyField, EllipsoidFollowsTheSoftFalloff) {
  const BlobbyField f = parse(1, {1001, 0}, floats_of(matrix(2.0, 1, 0, 0)));
  std::vector<double> scratch;
  for (double r : {0.0, 0.3, 0.9, 1.5, 1.99, 2.5}) {
    const double q = r / 2.0, want = q < 1 ? std::pow(1 - q * q, 3) : 0.0;
    EXPECT_NEAR(f.value(DVec3(1 + r, 0, 0), scratch), want, 1e-12) << r;
    EXPECT_NEAR(f.value(DVec3(1, 0, -r), scratch), want, 1e-12) << r;
  }
}

// A field using every primitive and operator, for gradient and restriction checks.
BlobbyField every_op() {
  std::string f = matrix(1.0) + matrix(0.8, 0.6, 0.1, 0) + matrix(1.2, -0.3, 0.4, 0.2) +
                  "-0.5 0 0  0.5 0.2 0  0.4 " + matrix(1.0) + "0.3 2";
  return parse(5, {1001, 0,  1001, 16, 1001, 32, 1002, 48, 1000, 71,  // leaves 0..4
                   0,    2,  0,    1,                                 // 5: add
                   1,    2,  2,    4,                                 // 6: multiply
                   2,    2,  5,    3,                                 // 7: max
                   3,    2,  7,    6,                                 // 8: min
                   4,    5,  6,                                       // 9: subtract
                   5,    9,  4,             // 10: divide by the constant 0.3
                   6,    10,                // 11: negate
                   7,    11,                // 12: identity
                   0,    3,  12,   7,  8},  // 13: add
               floats_of(f));
}

TEST(BlobbyField, GradientMatchesFiniteDifferences) {
  const BlobbyField f = every_op();
  std::vector<double> s;
  int checked = 0;
  for (int k = 0; k < 60; ++k) {
    const DVec3 p(std::sin(k * 1.3) * 0.9, std::cos(k * 0.7) * 0.8, std::sin(k * 2.1) * 0.6);
    const BlobSample g = f.sample(p);
    EXPECT_NEAR(g.value, f.value(p, s), 1e-12);
    const double h = 1e-6;
    DVec3 fd;
    for (int a = 0; a < 3; ++a) {
      DVec3 d(0.0);
      d[a] = h;
      fd[a] = (f.value(p + d, s) - f.value(p - d, s)) / (2 * h);
    }
    if (glm::length(fd - g.gradient) > 1e-4 * (1 + glm::length(fd))) {
      // A max or min switching operands between the probes: not smooth there.
      ADD_FAILURE() << "at " << p.x << "," << p.y << "," << p.z << ": " << g.gradient.x << ","
                    << g.gradient.y << "," << g.gradient.z << " vs " << fd.x << "," << fd.y << ","
                    << fd.z;
      continue;
    }
    checked += glm::length(fd) > 1e-3;
  }
  EXPECT_GT(checked, 30);
}

TEST(BlobbyField, RestrictedFieldIsTheSameInsideItsBox) {
  const BlobbyField f = every_op();
  std::vector<double> s;
  for (int k = 0; k < 8; ++k) {
    Box3 box;
    const DVec3 c(std::sin(k) * 1.5, std::cos(k * 1.7) * 1.2, 0.3 * k - 1);
    box.extend(c - DVec3(0.2));
    box.extend(c + DVec3(0.2));
    const BlobbyField r = f.restricted(box);
    EXPECT_LE(r.code().size(), f.code().size());
    for (int m = 0; m < 20; ++m) {
      const DVec3 p = c + 0.2 * DVec3(std::sin(m * 0.9), std::cos(m * 1.1), std::sin(m * 1.9));
      EXPECT_NEAR(r.value(p, s), f.value(p, s), 1e-12);
      EXPECT_LT(glm::length(r.sample(p).gradient - f.sample(p).gradient), 1e-9);
    }
  }
  // Far from every leaf only constants are left.
  Box3 far;
  far.extend(DVec3(50));
  far.extend(DVec3(51));
  double c = 0;
  EXPECT_TRUE(f.restricted(far).constant(c));
  EXPECT_NEAR(c, f.value(DVec3(50.5), s), 1e-12);
}

TEST(BlobbyField, BoundHoldsOnlyWhatCanReachTheSurface) {
  // A sphere minus a long ellipsoid: the tunnel's leaf only lowers the field, so the bound is
  // the sphere's support; added, it reaches out to the ellipsoid's ends.
  const auto f = floats_of(matrix(2.0) + matrix(0.5, 0, 0, 0, 10));
  const Box3 sub = parse(2, {1001, 0, 1001, 16, 4, 0, 1}, f).bound();
  EXPECT_NEAR(sub.lo.z, -2.0, 1e-12);
  EXPECT_NEAR(sub.hi.z, 2.0, 1e-12);
  EXPECT_NEAR(sub.hi.x, 2.0, 1e-12);
  const Box3 add = parse(2, {1001, 0, 1001, 16, 0, 2, 0, 1}, f).bound();
  EXPECT_NEAR(add.hi.z, 10.0, 1e-12);
  // Negated, the far field (1 - 0) is above 0.5, and the surface is where the sphere lowers it.
  const auto g = floats_of(matrix(2.0) + "1");
  const Box3 neg = parse(2, {1001, 0, 1000, 16, 6, 0, 0, 2, 1, 2}, g).bound();
  EXPECT_NEAR(neg.hi.y, 2.0, 1e-12);
}

TEST(BlobbyMesh, ClosedOnTheSurfaceAndFacingOut) {
  // Two spheres of radius 1 whose fields merge; cells of 0.1.
  const BlobbyField f =
      parse(2, {1001, 0, 1001, 16, 0, 2, 0, 1}, floats_of(matrix(1.0, -0.5) + matrix(1.0, 0.5)));
  const BlobbyMesh m = polygonize_blobby(f, 0.1, kMaxBlobbyCells, true);
  ASSERT_GT(m.polygons.size(), 500u);
  std::vector<double> s;
  for (size_t v = 0; v < m.P.size(); ++v) {
    ASSERT_NEAR(f.value(m.P[v], s), 0.5, 1e-7) << v;
    const DVec3 g = f.sample(m.P[v]).gradient;
    EXPECT_GT(glm::dot(m.N[v], -glm::normalize(g)), 0.999999);
  }
  // Every edge is shared by exactly two polygons, once each way: a closed, oriented surface.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& q : m.polygons) {
    const int n = q[3] < 0 ? 3 : 4;
    for (int c = 0; c < n; ++c) ++edges[{q[c], q[(c + 1) % n]}];
    // Facing out: away from the nearer centre, as the vertices' normals do.
    const DVec3 nrm = glm::cross(m.P[q[1]] - m.P[q[0]], m.P[q[2]] - m.P[q[0]]);
    const DVec3 centre(m.P[q[0]].x < 0 ? -0.5 : 0.5, 0, 0);
    EXPECT_GT(glm::dot(nrm, m.P[q[0]] - centre), 0);
  }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1) << e.first << "-" << e.second;
    EXPECT_EQ(edges.count({e.second, e.first}), 1u) << e.first << "-" << e.second;
  }
  // The leaf weights are the leaves' own fields.
  ASSERT_EQ(m.weight_start.size(), m.P.size() + 1);
  for (size_t v = 0; v < m.P.size(); v += 37) {
    double sum = 0;
    for (uint32_t w = m.weight_start[v]; w < m.weight_start[v + 1]; ++w) sum += m.weights[w].second;
    EXPECT_NEAR(sum, 0.5, 1e-6);  // they add up to the field
  }
}

TEST(Blobby, EllipsoidSilhouetteHasTheAnalyticRadius) {
  // Scale 100: the iso-surface is a sphere of radius 100 kIsoRadius = 45.42 pixels.
  auto out = render_text(scene("Blobby 1 [1001 0] [" + matrix(100) + "] [\"\"]"));
  const double r = 100 * kIsoRadius, expect = kPi * r * r, got = coverage(out.frame.image);
  std::printf("ellipsoid: iso radius %.3f px, coverage %.1f vs %.1f (error %.3f%%)\n", r, got,
              expect, 100 * (got / expect - 1));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 100, 100, 3), 1.0f);
  EXPECT_FLOAT_EQ(pixel(out.frame.image, 100, 100 - 48, 3), 0.0f);  // just outside
}

// One ellipsoid blob with the matrix `m`.
std::string blob_of(const std::string& m) { return "Blobby 1 [1001 0] [" + m + "] [\"\"]\n"; }

// A frame with the shutter open over [0, 1] of `motion` (a motion block's requests) and then
// `body`.
FrameImage moving(const std::string& motion, const std::string& body = "") {
  return render_text("Shutter 0 1\n" + scene("MotionBegin [0 1]\n" + motion + "MotionEnd\n" + body))
      .frame.image;
}

TEST(Blobby, MovesUnderAMovingTransform) {
  // Polygonized once and carried by the transform: 40 pixels across the image plane over the
  // shutter, the same area, blurred, and its sweep reaching 40 pixels further.
  const std::string blob = blob_of(matrix(100));
  const FrameImage still = render_text(scene(blob)).frame.image;
  const FrameImage moved = moving("Translate -20 0 0\nTranslate 20 0 0\n", blob);
  EXPECT_NEAR(coverage(moved) / coverage(still), 1.0, 0.01);
  const double r = 100 * kIsoRadius;
  EXPECT_GT(pixel(moved, int(100 + 20 + r - 2), 100, 3), 0.0f);  // covered at the end only
  EXPECT_LT(pixel(moved, int(100 + 20 + r - 2), 100, 3), 0.5f);
  EXPECT_FLOAT_EQ(pixel(still, int(100 + 20 + r - 2), 100, 3), 0.0f);
  // Turning a quarter about the view axis: the keys pair the same polygons (whatever order the
  // turned mesh would sort into), and each vertex moves along the chord between them, as
  // motion blur interpolates, so the ellipse at time t is scaled by |(1 - t) + t e^(i 90)|:
  // its mean area is 2/3 + cos(90)/3 of the still one's.
  const std::string squashed = "Scale 1 0.5 1\n" + blob;
  const FrameImage flat = render_text(scene(squashed)).frame.image;
  const FrameImage turned = moving("Rotate 0 0 0 1\nRotate 90 0 0 1\n", squashed);
  EXPECT_NEAR(coverage(turned) / coverage(flat), 2.0 / 3.0, 0.01);
}

TEST(Blobby, MotionBlockDeformsTheField) {
  // Two time samples of one blob: moved 40 pixels, the same sweep as a moving transform; grown
  // by a fifth, the radius grows linearly over the shutter, so the area is pi r^2 times the
  // mean of (1 + t/5)^2 = 1 + 1/5 + 1/75.
  const std::string still_blob = blob_of(matrix(100));
  const FrameImage still = render_text(scene(still_blob)).frame.image;
  const FrameImage moved = moving(blob_of(matrix(100, -20)) + blob_of(matrix(100, 20)));
  EXPECT_NEAR(coverage(moved) / coverage(still), 1.0, 0.01);
  const double r = 100 * kIsoRadius;
  EXPECT_GT(pixel(moved, int(100 + 20 + r - 2), 100, 3), 0.0f);  // covered at the end only
  EXPECT_LT(pixel(moved, int(100 + 20 + r - 2), 100, 3), 0.5f);
  const FrameImage grown = moving(still_blob + blob_of(matrix(120)));
  EXPECT_NEAR(coverage(grown) / coverage(still), 1.0 + 0.2 + 0.04 / 3.0, 0.015);
  // Samples of different code are an error naming the request.
  Diagnostics diag;
  BuildResult bad = test::load_text("Shutter 0 1\n" + scene("MotionBegin [0 1]\n" + still_blob +
                                                            "Blobby 1 [1002 0] [0 0 0 1 0 0 0.5 " +
                                                            matrix(100) + "] [\"\"]\nMotionEnd\n"),
                                    diag);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.errors[0].find("same code"), std::string::npos) << bad.errors[0];
  EXPECT_NE(bad.errors[0].find(":"), std::string::npos);
}

TEST(Blobby, NonUniformEllipsoidIsAnEllipse) {
  // Scale 120 x 60 (x, y): an ellipse of semi-axes 120 r and 60 r.
  std::string m = "120 0 0 0  0 60 0 0  0 0 80 0  0 0 0 1";
  auto out = render_text(scene("Blobby 1 [1001 0] [" + m + "] [\"\"]"));
  const double expect = kPi * 120 * kIsoRadius * 60 * kIsoRadius, got = coverage(out.frame.image);
  std::printf("ellipse: coverage %.1f vs %.1f (error %.3f%%)\n", got, expect,
              100 * (got / expect - 1));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
}

TEST(Blobby, SegmentBlobIsAStadium) {
  // Segment from x = -50 to 50, radius 30: the iso-surface is a capsule of radius 30 r.
  auto out = render_text(scene("Blobby 1 [1002 0] [-50 0 0  50 0 0  30 " + matrix(1) + "] [\"\"]"));
  const double rho = 30 * kIsoRadius, expect = 2 * rho * 100 + kPi * rho * rho;
  const double got = coverage(out.frame.image);
  std::printf("segment: coverage %.1f vs %.1f (error %.3f%%)\n", got, expect,
              100 * (got / expect - 1));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
}

TEST(Blobby, TwoBlobsAddAndMerge) {
  // Spheres of scale 60 (iso radius 27.25) 60 apart: alone their discs do not touch, but
  // their fields add to 0.84 between them.
  const std::string leaves = std::string("[") + matrix(60, -30) + matrix(60, 30) + "] [\"\"]";
  auto added = render_text(scene("Blobby 2 [1001 0 1001 16 0 2 0 1] " + leaves));
  auto separate = render_text(scene("Blobby 2 [1001 0 1001 16 2 2 0 1] " + leaves));  // max
  const double r = 60 * kIsoRadius, discs = 2 * kPi * r * r;
  const double a = coverage(added.frame.image), s = coverage(separate.frame.image);
  std::printf("two blobs: added %.1f, max %.1f, two discs %.1f\n", a, s, discs);
  EXPECT_NEAR(s / discs, 1.0, 0.01);                             // max: the union of two spheres
  EXPECT_GT(a, 1.1 * discs);                                     // add: merged, and grown
  EXPECT_FLOAT_EQ(pixel(added.frame.image, 100, 100, 3), 1.0f);  // the bridge
  EXPECT_FLOAT_EQ(pixel(separate.frame.image, 100, 100, 3), 0.0f);
}

// Whether the column through (x, y) meets f_big - f_small >= 1/2 (the fields of the
// subtract test), searched along z.
bool tunnel_covers(double x, double y) {
  auto f = [](double r2) { return r2 < 1 ? (1 - r2) * (1 - r2) * (1 - r2) : 0.0; };
  const double rr = x * x + y * y;
  for (double z = 0; z <= 100; z += 0.5)
    if (f((rr + z * z) / 1e4) - f(rr / 625 + z * z / 160000) >= 0.5) return true;
  return false;
}

TEST(Blobby, SubtractMakesAHole) {
  // A sphere minus an ellipsoid drawn out along the view axis: a tunnel through it.
  const std::string leaves = "[" + matrix(100) + matrix(25, 0, 0, 0, 400) + "] [\"\"]";
  auto holed = render_text(scene("Blobby 2 [1001 0 1001 16 4 0 1] " + leaves));
  auto whole = render_text(scene("Blobby 1 [1001 0] [" + matrix(100) + "] [\"\"]"));
  EXPECT_FLOAT_EQ(pixel(holed.frame.image, 100, 100, 3), 0.0f);  // through the hole
  EXPECT_FLOAT_EQ(pixel(holed.frame.image, 100 + 6, 100, 3), 0.0f);
  EXPECT_FLOAT_EQ(pixel(whole.frame.image, 100, 100, 3), 1.0f);
  EXPECT_FLOAT_EQ(pixel(holed.frame.image, 100 + 35, 100, 3), 1.0f);  // the ring
  // The silhouette with its hole, from the fields themselves at 4 x 4 points a pixel.
  double expect = 0;
  for (int y = -50; y < 50; ++y)
    for (int x = -50; x < 50; ++x)
      for (int k = 0; k < 16; ++k)
        expect += tunnel_covers(x + (k % 4 + 0.5) / 4, y + (k / 4 + 0.5) / 4) / 16.0;
  const double got = coverage(holed.frame.image);
  std::printf("subtract: coverage %.1f vs %.1f (error %.3f%%), whole %.1f\n", got, expect,
              100 * (got / expect - 1), coverage(whole.frame.image));
  EXPECT_NEAR(got / expect, 1.0, 0.01);
}

TEST(Blobby, VertexColoursBlendByField) {
  // Apart, each blob has its own leaf's colour; where they merge, a mix of both.
  auto apart = render_text(scene("Blobby 2 [1001 0 1001 16 0 2 0 1] [" + matrix(40, -50) +
                                 matrix(40, 50) + "] [\"\"] \"vertex color Cs\" [1 0 0  0 0 1]"));
  EXPECT_NEAR(pixel(apart.frame.image, 50, 100, 0), 1.0f, 1e-5);
  EXPECT_NEAR(pixel(apart.frame.image, 50, 100, 2), 0.0f, 1e-5);
  EXPECT_NEAR(pixel(apart.frame.image, 150, 100, 2), 1.0f, 1e-5);
  auto merged = render_text(scene("Blobby 2 [1001 0 1001 16 0 2 0 1] [" + matrix(60, -30) +
                                  matrix(60, 30) + "] [\"\"] \"varying color Cs\" [1 0 0  0 0 1]"));
  // Equal fields midway: the two pixels either side of it mirror each other.
  for (int c : {0, 2})
    EXPECT_NEAR(
        0.5 * (pixel(merged.frame.image, 99, 100, c) + pixel(merged.frame.image, 100, 100, c)),
        0.5f, 0.005);
  EXPECT_GT(pixel(merged.frame.image, 99, 100, 0), pixel(merged.frame.image, 100, 100, 0));
}

TEST(Blobby, NormalsFaceOutUnderMirrorsAndFollowOrientation) {
  // Ng . I < 0 where the surface faces the camera: white when it faces out towards the eye.
  test::ShaderScene sc;
  sc.write("facing.sl", "surface facing() { Oi = 1; Ci = (Ng . I < 0) ? 1 : 0; }\n");
  const std::string b = "Blobby 1 [1001 0] [" + matrix(100) + "] [\"\"]\n";
  for (auto [pre, want] : {std::pair{"", 1.0f},
                           {"Scale -1 1 1\n", 1.0f},
                           {"Orientation \"inside\"\n", 0.0f},
                           {"Scale 1 1 -1\n", 1.0f}}) {
    auto px =
        sc.render(std::string(kOrtho200) + "WorldBegin\nSurface \"facing\"\nTranslate 0 0 300\n" +
                  pre + b + "WorldEnd\n");
    ASSERT_FALSE(px.empty());
    EXPECT_FLOAT_EQ(px[(100 * 200 + 100) * 4], want) << pre;
    EXPECT_FLOAT_EQ(px[(100 * 200 + 100) * 4 + 3], 1.0f) << pre;
  }
}

TEST(Blobby, MatteShadingFollowsLambert) {
  // The analytic gradient's normals: a matte blob shades as the sphere it is.
  std::string rib = std::string(kOrtho200) +
                    "WorldBegin\nLightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [-1 -1 2]\n"
                    "Surface \"matte\" \"Ka\" 0 \"Kd\" 1\nTranslate 0 0 300\n"
                    "Blobby 1 [1001 0] [" +
                    matrix(180) + "] [\"\"]\nWorldEnd\n";
  auto out = render_text(rib);
  const double R = 180 * kIsoRadius;  // 81.8 pixels
  const Vec3 L = glm::normalize(Vec3(1, 1, -2));
  int checked = 0;
  for (int y = 30; y < 170; y += 7)
    for (int x = 30; x < 170; x += 7) {
      const double cx = x + 0.5 - 100, cy = 100 - (y + 0.5), rr = cx * cx + cy * cy;
      if (rr > 0.8 * R * R) continue;
      const Vec3 N(cx / R, cy / R, -std::sqrt(R * R - rr) / R);
      const double expect = glm::dot(N, L);
      if (expect < 0.1) continue;
      EXPECT_NEAR(pixel(out.frame.image, x, y, 0) / expect, 1.0, 0.01) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

// A sphere of radius 20 on line 7 of the scene after `options`: it warns that its lattice is
// over limit "blobbycells" (`limit` cells) and is polygonized in coarser cells, in
// more than `min_quads` and fewer than `max_quads` quads.
void expect_coarsened(const std::string& options, const std::string& limit, size_t min_quads,
                      size_t max_quads = SIZE_MAX) {
  Diagnostics diag;
  auto r = test::load_text(
      options +
          "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -32 32 -32 32\n"
          "WorldBegin\nTranslate 0 0 100\nBlobby 1 [1001 0] [" +
          matrix(20) + "] [\"\"]\nWorldEnd\n",
      diag);
  ASSERT_TRUE(r.ok()) << r.errors[0];
  bool warned = false;
  for (const auto& w : diag.warnings())
    warned = warned || (w.find("test.rib:7") != std::string::npos &&
                        w.find("over limit \"blobbycells\" (" + limit) != std::string::npos);
  EXPECT_TRUE(warned);
  ASSERT_EQ(r.frames.size(), 1u);
  ASSERT_EQ(r.frames[0]->primitives.size(), 1u);
  const auto& quads = dynamic_cast<const BlobbyQuads&>(*r.frames[0]->primitives[0].shape);
  EXPECT_GT(quads.items(), min_quads);
  EXPECT_LT(quads.items(), max_quads);
}

TEST(Blobby, TooManyCellsWarnsAndCoarsens) {
  expect_coarsened("ShadingRate 0.00001\n", "16777216", 1000);  // still a sphere, in coarser cells
}

TEST(Blobby, TheCellLimitIsAnOptionOfTheScene) {
  expect_coarsened("Option \"limits\" \"blobbycells\" [4096]\n", "4096", 100,
                   4096 * 4);  // a coarse sphere
}

TEST(Blobby, BadInputIsAnErrorNamingFileAndLine) {
  const std::string m = "[" + matrix(1) + "] [\"\"]";
  const std::pair<std::string, const char*> cases[] = {
      {"Blobby 1 [1009 0] " + m, "unknown opcode"},
      {"Blobby 1 [1001 4] " + m, "float index 4 needs 16 floats"},
      {"Blobby 2 [1001 0 1001 0 0 2 0 2] " + m, "operand 2 is not an earlier instruction"},
      {"Blobby 1 [1001 0 6 1] " + m, "operand 1 is not an earlier instruction"},
      {"Blobby 1 [1001 0 0 0] " + m, "at least one operand"},
      {"Blobby 1 [1001 0 4 0] " + m, "the code ends before its operands"},
      {"Blobby 2 [1001 0] " + m, "nleaf is 2 but the code holds 1"},
      {"Blobby 1 [1001 0] [0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 1] [\"\"]", "singular"},
      {"Blobby 1 [1003 3 0] [0 0 0 0] [\"\"]", "string index 3 out of range"},
      {"Blobby 1 [1001 0] " + m + " \"vertex color Cs\" [1 0 0  0 1 0]", "\"Cs\" has 6 values"},
      {"Blobby 1 [1001 0.5] " + m, "non-integer"},
  };
  for (const auto& [blobby, what] : cases) {
    Diagnostics diag;
    auto r = test::load_text("WorldBegin\n\n" + blobby + "\nWorldEnd\n", diag);
    ASSERT_FALSE(r.ok()) << blobby;
    EXPECT_NE(r.errors[0].find("test.rib:3: Blobby"), std::string::npos) << r.errors[0];
    EXPECT_NE(r.errors[0].find(what), std::string::npos) << r.errors[0];
  }
}

TEST(Blobby, SameBytesAtBucketSize8And32) {
  const std::string rib = scene("Blobby 2 [1001 0 1001 16 0 2 0 1] [" + matrix(60, -30) +
                                    matrix(60, 30) + "] [\"\"] \"vertex color Cs\" [1 0 0  0 0 1]",
                                "matte");
  RenderSettings a, b;
  a.bucket_size = 8;
  b.bucket_size = 32;
  const auto x = render_text(rib, a), y = render_text(rib, b);
  EXPECT_GT(coverage(x.frame.image), 4000);
  EXPECT_EQ(x.frame.image.rgba(), y.frame.image.rgba());
}

TEST(Blobby, EmptyBlobbyIsNothing) {
  Diagnostics diag;
  auto r = test::load_text("WorldBegin\nBlobby 0 [] [] []\nSphere 1 -1 1 360\nWorldEnd\n", diag);
  ASSERT_TRUE(r.ok()) << r.errors[0];
  EXPECT_EQ(r.frames[0]->primitives.size(), 1u);  // the sphere
}

TEST(Blobby, RepellerWarnsAndAddsNothing) {
  Diagnostics diag;
  auto r =
      test::load_text(std::string(kOrtho200) +
                          "WorldBegin\nTranslate 0 0 300\nBlobby 2 [1001 0 1003 0 16 0 2 0 1] [" +
                          matrix(100) + " 1 1 1 1] [\"ground.shad\"]\nWorldEnd\n",
                      diag);
  ASSERT_TRUE(r.ok()) << r.errors[0];
  bool warned = false;
  for (const auto& w : diag.warnings()) warned = warned || w.find("1003") != std::string::npos;
  EXPECT_TRUE(warned);
  ASSERT_EQ(r.frames[0]->primitives.size(), 1u);
  EXPECT_GT(dynamic_cast<const BlobbyQuads&>(*r.frames[0]->primitives[0].shape).items(), 100u);
}

}  // namespace
}  // namespace reyes
