// Every shape: its bound holds every diced point, over the whole range and over pieces;
// split children cover the parent.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "common/geometry/bicubic_patch.h"
#include "common/geometry/bilinear_patch.h"
#include "common/geometry/patch_mesh.h"
#include "common/geometry/quadric.h"
#include "common/rib/params.h"

namespace reyes {
namespace {

Mat4 some_transform(int seed) {
  Mat4 m = glm::translate(Mat4(1.0), DVec3(0.3 * seed, -0.2, 5.0 + seed));
  m = glm::rotate(m, 0.4 + seed, glm::normalize(DVec3(1, 2, 0.5 + seed)));
  return glm::scale(m, DVec3(1.0, 0.7 + 0.1 * seed, 1.3));
}

std::vector<std::shared_ptr<Shape>> all_shapes() {
  std::vector<std::shared_ptr<Shape>> out;
  int seed = 0;
  auto q = [&](QuadricParams p) {
    out.push_back(std::make_shared<QuadricShape>(p, some_transform(seed++)));
  };
  q({QuadricKind::Sphere, 1.5, -1.0, 1.2, 0, {}, {}, 300});
  q({QuadricKind::Sphere, 1.0, -1.0, 1.0, 0, {}, {}, 360});
  q({QuadricKind::Cone, 2.0, 1.0, 0, 0, {}, {}, 270});
  q({QuadricKind::Cylinder, 1.0, -0.5, 1.5, 0, {}, {}, 360});
  QuadricParams h{QuadricKind::Hyperboloid};
  h.p1 = DVec3(1, -0.5, -1);
  h.p2 = DVec3(0.2, 1, 1);
  h.thetamax = 360;
  q(h);
  q({QuadricKind::Paraboloid, 1.0, 0.0, 2.0, 0, {}, {}, 330});
  q({QuadricKind::Disk, 0.5, 1.2, 0, 0, {}, {}, 360});
  q({QuadricKind::Torus, 1.0, 0.3, 0, 360, {}, {}, 360});
  q({QuadricKind::Torus, 1.0, 0.4, -90, 180, {}, {}, 200});
  out.push_back(std::make_shared<BilinearPatch>(
      std::array<DVec3, 4>{DVec3(0, 0, 3), DVec3(2, 0, 4), DVec3(0, 2, 5), DVec3(2, 3, 2)}));
  std::array<DVec3, 16> cp;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      cp[j * 4 + i] = DVec3(i + 0.3 * U(rng), j + 0.3 * U(rng), 4 + U(rng));
  out.push_back(std::make_shared<BicubicPatch>(cp));
  return out;
}

void expect_bound_holds(const Shape& s, const ParamRange& r, const char* what) {
  Box3 b = s.bound(r);
  SurfaceSamples pts;
  s.eval(r, 40, 40, pts);
  for (const Vec3& p : pts.P)
    ASSERT_TRUE(b.contains(DVec3(p), 1e-6))
        << s.kind() << " " << what << " point " << p.x << "," << p.y << "," << p.z;
}

TEST(Shapes, BoundHoldsEveryDicedPoint) {
  for (const auto& s : all_shapes()) {
    expect_bound_holds(*s, {}, "full");
    expect_bound_holds(*s, {0.1, 0.35, 0.6, 0.95}, "piece");
    expect_bound_holds(*s, {0.5, 0.5 + 1.0 / 1024, 0.0, 1.0 / 1024}, "tiny piece");
  }
}

TEST(Shapes, SplitChildrenCoverTheParent) {
  for (const auto& s : all_shapes()) {
    ParamRange parent{0.2, 0.9, 0.1, 0.7};
    for (int dir = 0; dir < 2; ++dir) {
      ParamRange a = parent, b = parent;
      if (dir == 0)
        a.u1 = b.u0 = 0.5 * (parent.u0 + parent.u1);
      else
        a.v1 = b.v0 = 0.5 * (parent.v0 + parent.v1);
      // The children's ranges tile the parent's.
      EXPECT_EQ(dir == 0 ? a.u0 : a.v0, dir == 0 ? parent.u0 : parent.v0);
      EXPECT_EQ(dir == 0 ? b.u1 : b.v1, dir == 0 ? parent.u1 : parent.v1);
      Box3 ba = s->bound(a), bb = s->bound(b);
      SurfaceSamples pts;
      s->eval(parent, 33, 33, pts);
      for (const Vec3& p : pts.P)
        ASSERT_TRUE(ba.contains(DVec3(p), 1e-6) || bb.contains(DVec3(p), 1e-6)) << s->kind();
      // Shared edge: both children evaluate it to the same points.
      SurfaceSamples ea, eb;
      s->eval(a, 8, 8, ea);
      s->eval(b, 8, 8, eb);
      for (int k = 0; k <= 8; ++k) {
        int ia = dir == 0 ? k * 9 + 8 : 8 * 9 + k, ib = dir == 0 ? k * 9 : k;
        EXPECT_EQ(ea.P[ia], eb.P[ib]) << s->kind();
      }
    }
  }
}

TEST(Shapes, SphereIsOnItsRadius) {
  QuadricShape sphere({QuadricKind::Sphere, 2.0, -2.0, 2.0, 0, {}, {}, 360}, Mat4(1.0));
  SurfaceSamples pts;
  sphere.eval({}, 16, 16, pts);
  for (size_t i = 0; i < pts.P.size(); ++i) {
    EXPECT_NEAR(glm::length(pts.P[i]), 2.0f, 1e-5f);
    // dPdu x dPdv points outward (away from the centre) by RenderMan's convention.
    Vec3 n = glm::cross(pts.dPdu[i], pts.dPdv[i]);
    if (glm::length(n) > 1e-4f) {
      EXPECT_GT(glm::dot(n, pts.P[i]), 0.0f);
    }
  }
}

// A b-spline patch mesh converted to Bezier form evaluates like the b-spline basis itself.
TEST(PatchMesh, BasisConversionMatchesDirectEvaluation) {
  Basis bs = *standard_basis("b-spline");
  PatchMeshSpec spec;
  spec.bicubic = true;
  spec.nu = 5;
  spec.nv = 4;
  spec.ubasis = spec.vbasis = bs;
  RibRequest req;
  req.name = "PatchMesh";
  RibValue key, val;
  key.kind = RibValue::Kind::String;
  key.string = "P";
  val.kind = RibValue::Kind::NumberArray;
  std::vector<DVec3> grid;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) {
      DVec3 p(i, j, std::sin(i * 1.3) + std::cos(j * 0.7));
      grid.push_back(p);
      val.numbers.insert(val.numbers.end(), {p.x, p.y, p.z});
    }
  req.args = {key, val};
  Declarations decls;
  ParamList params = ParamList::parse(req, 0, decls);
  auto shapes = build_patch_mesh(spec, params, Mat4(1.0), false, {}, "PatchMesh");
  ASSERT_EQ(shapes.size(), 2u);  // (5-4)/1+1 = 2 along u, 1 along v
  auto basis_weights = [&](double t, double w[4]) {
    double T[4] = {t * t * t, t * t, t, 1};
    for (int j = 0; j < 4; ++j) {
      w[j] = 0;
      for (int k = 0; k < 4; ++k) w[j] += T[k] * bs.m[k * 4 + j];
    }
  };
  for (int patch = 0; patch < 2; ++patch) {
    SurfaceSamples pts;
    shapes[patch]->eval({}, 4, 4, pts);
    for (int vj = 0; vj <= 4; ++vj)
      for (int ui = 0; ui <= 4; ++ui) {
        double wu[4], wv[4];
        basis_weights(ui / 4.0, wu);
        basis_weights(vj / 4.0, wv);
        DVec3 expect(0.0);
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) expect += wv[a] * wu[b] * grid[a * 5 + patch + b];
        Vec3 got = pts.P[vj * 5 + ui];
        EXPECT_NEAR(got.x, expect.x, 1e-5);
        EXPECT_NEAR(got.y, expect.y, 1e-5);
        EXPECT_NEAR(got.z, expect.z, 1e-5);
      }
  }
}

TEST(PatchMesh, BadDimensionsAreErrors) {
  PatchMeshSpec spec;
  spec.bicubic = true;
  spec.nu = 5;
  spec.nv = 4;
  spec.ubasis = spec.vbasis = *standard_basis("bezier");  // step 3: 5 does not fit
  ParamList empty;
  EXPECT_THROW(build_patch_mesh(spec, empty, Mat4(1.0), false, {}, "PatchMesh"), SceneError);
}

}  // namespace
}  // namespace reyes
