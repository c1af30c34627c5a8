#include "common/geometry/triangulate.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace reyes {

namespace {

using V2 = glm::dvec2;

double cross2(const V2& a, const V2& b, const V2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double signed_area(const std::vector<V2>& pts, const std::vector<int>& idx) {
  double a = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    const V2& p = pts[idx[i]];
    const V2& q = pts[idx[(i + 1) % idx.size()]];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

bool segments_cross(const V2& a, const V2& b, const V2& c, const V2& d) {
  double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool point_in_triangle(const V2& p, const V2& a, const V2& b, const V2& c) {
  double d1 = cross2(a, b, p), d2 = cross2(b, c, p), d3 = cross2(c, a, p);
  return d1 >= 0 && d2 >= 0 && d3 >= 0;  // for a counter-clockwise triangle
}

// Joins each hole into the outer ring with a two-way bridge to a visible outer vertex.
std::vector<int> merge_holes(const std::vector<V2>& pts, std::vector<int> outer,
                             std::vector<std::vector<int>> holes) {
  // Rightmost holes first, so bridges from later holes see the merged ring.
  std::sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {
    auto mx = [&](const std::vector<int>& h) {
      double m = -1e300;
      for (int i : h) m = std::max(m, pts[i].x);
      return m;
    };
    return mx(a) > mx(b);
  });
  for (size_t h = 0; h < holes.size(); ++h) {
    const auto& hole = holes[h];
    size_t hm = 0;
    for (size_t i = 1; i < hole.size(); ++i)
      if (pts[hole[i]].x > pts[hole[hm]].x) hm = i;
    const V2& M = pts[hole[hm]];
    std::vector<size_t> order(outer.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return glm::length(pts[outer[a]] - M) < glm::length(pts[outer[b]] - M);
    });
    size_t best = order.empty() ? 0 : order[0];
    for (size_t cand : order) {
      const V2& V = pts[outer[cand]];
      bool blocked = false;
      auto check_ring = [&](const std::vector<int>& ring) {
        for (size_t i = 0; i < ring.size() && !blocked; ++i)
          if (segments_cross(M, V, pts[ring[i]], pts[ring[(i + 1) % ring.size()]])) blocked = true;
      };
      check_ring(outer);
      for (size_t k = h; k < holes.size() && !blocked; ++k) check_ring(holes[k]);
      if (!blocked) {
        best = cand;
        break;
      }
    }
    std::vector<int> merged(outer.begin(), outer.begin() + best + 1);
    for (size_t i = 0; i <= hole.size(); ++i) merged.push_back(hole[(hm + i) % hole.size()]);
    merged.push_back(outer[best]);
    merged.insert(merged.end(), outer.begin() + best + 1, outer.end());
    outer = std::move(merged);
  }
  return outer;
}

}  // namespace

std::vector<std::array<int, 3>> triangulate(const std::vector<std::vector<V2>>& loops) {
  std::vector<V2> pts;
  std::vector<std::vector<int>> rings;
  for (const auto& loop : loops) {
    std::vector<int> ring;
    for (const V2& p : loop) {
      ring.push_back(static_cast<int>(pts.size()));
      pts.push_back(p);
    }
    rings.push_back(std::move(ring));
  }
  std::vector<std::array<int, 3>> tris;
  if (rings.empty() || rings[0].size() < 3) return tris;
  if (std::abs(signed_area(pts, rings[0])) <= 0.0) return tris;
  if (signed_area(pts, rings[0]) < 0) std::reverse(rings[0].begin(), rings[0].end());
  std::vector<std::vector<int>> holes;
  for (size_t i = 1; i < rings.size(); ++i) {
    if (rings[i].size() < 3 || signed_area(pts, rings[i]) == 0.0) continue;
    if (signed_area(pts, rings[i]) > 0) std::reverse(rings[i].begin(), rings[i].end());
    holes.push_back(rings[i]);
  }
  std::vector<int> poly = merge_holes(pts, rings[0], holes);
  // Ear clipping; bounded: each pass removes one vertex or falls back to the first convex one.
  while (poly.size() > 3) {
    const size_t n = poly.size();
    size_t ear = n, convex = n;
    for (size_t i = 0; i < n && ear == n; ++i) {
      int a = poly[(i + n - 1) % n], b = poly[i], c = poly[(i + 1) % n];
      if (cross2(pts[a], pts[b], pts[c]) <= 0) continue;
      if (convex == n) convex = i;
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        int q = poly[k];
        if (q == a || q == b || q == c) continue;
        if (pts[q] == pts[a] || pts[q] == pts[b] || pts[q] == pts[c]) continue;
        if (point_in_triangle(pts[q], pts[a], pts[b], pts[c])) empty = false;
      }
      if (empty) ear = i;
    }
    if (ear == n) ear = convex == n ? 0 : convex;
    int a = poly[(ear + n - 1) % n], b = poly[ear], c = poly[(ear + 1) % n];
    if (cross2(pts[a], pts[b], pts[c]) > 0) tris.push_back({a, b, c});
    poly.erase(poly.begin() + static_cast<long>(ear));
  }
  if (cross2(pts[poly[0]], pts[poly[1]], pts[poly[2]]) > 0)
    tris.push_back({poly[0], poly[1], poly[2]});
  return tris;
}

std::vector<std::vector<V2>> project_loops(const std::vector<std::vector<DVec3>>& loops) {
  DVec3 n(0.0);
  for (const auto& loop : loops) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const DVec3& p = loop[i];
      const DVec3& q = loop[(i + 1) % loop.size()];
      n.x += (p.y - q.y) * (p.z + q.z);
      n.y += (p.z - q.z) * (p.x + q.x);
      n.z += (p.x - q.x) * (p.y + q.y);
    }
    break;  // the outer loop decides the plane
  }
  int axis = 2;
  DVec3 an = glm::abs(n);
  if (an.x >= an.y && an.x >= an.z)
    axis = 0;
  else if (an.y >= an.z)
    axis = 1;
  // Keep the outer loop's winding: flip one coordinate when the normal points down the axis.
  bool flip = n[axis] < 0;
  std::vector<std::vector<V2>> out;
  for (const auto& loop : loops) {
    std::vector<V2> l;
    for (const DVec3& p : loop) {
      V2 q = axis == 0 ? V2(p.y, p.z) : axis == 1 ? V2(p.z, p.x) : V2(p.x, p.y);
      if (flip) q.x = -q.x;
      l.push_back(q);
    }
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace reyes
