#include "common/geometry/triangulate.h"

#include <gtest/gtest.h>

namespace reyes {
namespace {

using V2 = glm::dvec2;

double area(const std::vector<std::vector<V2>>& loops,
            const std::vector<std::array<int, 3>>& tris) {
  std::vector<V2> pts;
  for (const auto& l : loops) pts.insert(pts.end(), l.begin(), l.end());
  double a = 0;
  for (const auto& t : tris) {
    V2 p = pts[t[0]], q = pts[t[1]], r = pts[t[2]];
    double c = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    EXPECT_GT(c, 0.0);  // every triangle keeps the outer loop's winding
    a += 0.5 * c;
  }
  return a;
}

TEST(Triangulate, ConcavePolygon) {
  std::vector<std::vector<V2>> l = {{{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}};
  auto t = triangulate(l);
  EXPECT_EQ(t.size(), 3u);
  EXPECT_NEAR(area(l, t), 16 - 6, 1e-12);
}

TEST(Triangulate, ClockwiseInputAndHoles) {
  std::vector<std::vector<V2>> l = {{{0, 0}, {0, 10}, {10, 10}, {10, 0}},
                                    {{2, 2}, {4, 2}, {4, 4}, {2, 4}},
                                    {{6, 6}, {8, 6}, {8, 8}, {6, 8}}};
  auto t = triangulate(l);
  EXPECT_NEAR(area(l, t), 100 - 4 - 4, 1e-9);
}

TEST(Triangulate, DegenerateInputGivesNothing) {
  EXPECT_TRUE(triangulate({{{0, 0}, {1, 1}, {2, 2}}}).empty());
  EXPECT_TRUE(triangulate({{{0, 0}, {1, 1}}}).empty());
  EXPECT_TRUE(triangulate({}).empty());
}

TEST(Triangulate, ProjectionKeepsWinding) {
  // A square in the x = 3 plane, counter-clockwise around -x.
  auto l = project_loops({{DVec3(3, 0, 0), DVec3(3, 0, 1), DVec3(3, 1, 1), DVec3(3, 1, 0)}});
  auto t = triangulate(l);
  EXPECT_EQ(t.size(), 2u);
  EXPECT_NEAR(area(l, t), 1.0, 1e-12);
}

}  // namespace
}  // namespace reyes
