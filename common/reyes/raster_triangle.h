#pragma once
// Rasterizing one micropolygon triangle: edge functions that every triangle sharing an edge
// evaluates to exactly opposite values (so each sample on it is claimed once), the strata of
// a pixel a bound can reach, and the triangle's setup, shared by the hider's paths
// (sample_buffer.cpp, sample_quad.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry/shape.h"
#include "common/reyes/grid.h"

namespace reyes::raster {

// Barycentric blend that returns the shared value exactly when all three agree, so an
// opaque surface gives an opacity of exactly 1 (and the A-buffer matches the depth path).
inline Color blend(const Color& a, const Color& b, const Color& c, float l0, float l1, float l2) {
  if (a == b && b == c) return a;
  return l0 * a + l1 * b + l2 * c;
}

// An edge function with a canonical vertex order (lexicographically smaller endpoint
// first), so the edge shared by two triangles gives exactly opposite values on both sides
// and every sample on it is claimed once. Set up once per triangle, evaluated per sample.
struct Edge {
  double ax, ay, dx, dy;
  Edge(float x0, float y0, float x1, float y1) {
    if (x1 < x0 || (x1 == x0 && y1 < y0)) {
      std::swap(x0, x1);
      std::swap(y0, y1);
    }
    ax = x0, ay = y0, dx = double(x1) - x0, dy = double(y1) - y0;
  }
  // The same value whichever triangle asks.
  double canonical(double px, double py) const { return dx * (py - ay) - dy * (px - ax); }
};

// Inside an edge: on the same side as the opposite vertex (whose value is `ref`); a sample
// exactly on the edge belongs to the side where the canonical edge function is positive.
inline bool claims(double e, double ref) { return e * ref > 0.0 || (e == 0.0 && ref > 0.0); }
// The same, without branches.
inline bool claims_flat(double e, double ref) {
  return (e * ref > 0.0) | ((e == 0.0) & (ref > 0.0));
}

// Point-in-triangle with barycentric weights (l0, l1, l2), for one sample at a time.
inline bool covers(const Vec3& v0, const Vec3& v1, const Vec3& v2, float sx, float sy, float& l0,
                   float& l1, float& l2) {
  const Edge E01(v0.x, v0.y, v1.x, v1.y), E12(v1.x, v1.y, v2.x, v2.y), E20(v2.x, v2.y, v0.x, v0.y);
  const double r01 = E01.canonical(v2.x, v2.y), r12 = E12.canonical(v0.x, v0.y),
               r20 = E20.canonical(v1.x, v1.y);
  if (r01 == 0.0 || r12 == 0.0 || r20 == 0.0) return false;
  const double e01 = E01.canonical(sx, sy), e12 = E12.canonical(sx, sy),
               e20 = E20.canonical(sx, sy);
  if (!claims(e01, r01) || !claims(e12, r12) || !claims(e20, r20)) return false;
  l2 = static_cast<float>(e01 / r01);
  l0 = static_cast<float>(e12 / r12);
  l1 = 1.0f - l0 - l2;
  return true;
}

// The strata [s0, s1] of a pixel's n along one axis (pixel p) whose samples can lie in
// [lo, hi]: sample_positions puts sample (sx, sy) at p + (sx + jitter) / n with jitter in
// [0, 1), so any other stratum's samples are outside and need no test. The margin covers
// the float rounding of the stored positions (a few ulps of p) with room to spare. Empty
// (s0 > s1) when none can.
inline void strata_in(float lo, float hi, int p, int n, int& s0, int& s1) {
  const double m = 4.0 * std::numeric_limits<float>::epsilon() * (std::abs(double(p)) + 1.0);
  const double a = std::clamp((double(lo) - p - m) * n, -1.0, double(n));
  const double b = std::clamp((double(hi) - p + m) * n, -1.0, double(n));
  // floor() without calling it: a and b lie in [-1, n], where truncation differs from it only
  // on (-1, 0), which gives s0 = 0 either way and s1 = -1 by the sign test.
  s0 = std::max(0, static_cast<int>(a));
  s1 = b < 0.0 ? -1 : std::min(n - 1, static_cast<int>(b));
}

// A sample of a micropolygon on the edge of a hole (keep 2): kept where the shape keeps
// its (u, v), interpolated like the colours.
inline bool trim_keeps(const Grid& g, const Shape* trim, int a, int b, int c, float l0, float l1,
                       float l2) {
  return !trim || trim->keeps_point(l0 * g.u[a] + l1 * g.u[b] + l2 * g.u[c],
                                    l0 * g.v[a] + l1 * g.v[b] + l2 * g.v[c]);
}

// A triangle of grid vertices v[0..2] set up for sampling: its edges, each edge's value at
// the opposite vertex (whose sign says which side is inside), and its raster bound.
struct RasterTriangle {
  int v[3];
  Edge E01, E12, E20;
  double r01 = 0, r12 = 0, r20 = 0;  // E01 at v2, E12 at v0, E20 at v1
  double inv01 = 0, inv12 = 0;
  float x0, x1, y0, y1;
  RasterTriangle(const Grid& g, int a, int b, int c)
      : v{a, b, c},
        E01(g.raster[a].x, g.raster[a].y, g.raster[b].x, g.raster[b].y),
        E12(g.raster[b].x, g.raster[b].y, g.raster[c].x, g.raster[c].y),
        E20(g.raster[c].x, g.raster[c].y, g.raster[a].x, g.raster[a].y) {
    const Vec3 &p0 = g.raster[a], &p1 = g.raster[b], &p2 = g.raster[c];
    r01 = E01.canonical(p2.x, p2.y);
    r12 = E12.canonical(p0.x, p0.y);
    r20 = E20.canonical(p1.x, p1.y);
    if (!degenerate()) inv01 = 1.0 / r01, inv12 = 1.0 / r12;
    x0 = std::min({p0.x, p1.x, p2.x}), x1 = std::max({p0.x, p1.x, p2.x});
    y0 = std::min({p0.y, p1.y, p2.y}), y1 = std::max({p0.y, p1.y, p2.y});
  }
  bool degenerate() const { return r01 == 0.0 || r12 == 0.0 || r20 == 0.0; }
  bool in_box(float sx, float sy) const {
    return (sx >= x0) & (sx <= x1) & (sy >= y0) & (sy <= y1);
  }
};

}  // namespace reyes::raster
