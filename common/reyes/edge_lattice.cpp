#include "common/reyes/edge_lattice.h"

#include <cmath>

namespace reyes {

namespace {

// The lattice point nearest parameter x and whether x lies off the lattice (split points
// that are lattice points are exact up to rounding).
EdgePoint nearest_point(const EdgeRef& e, double x) {
  const double t = (x - e.a) / (e.b - e.a) * e.T;
  const double r = std::round(t);
  return EdgePoint{static_cast<int>(r), std::abs(t - r) >= 1e-6};
}

}  // namespace

ParamRange edge_range(const EdgeRef& e, int side, double fixed) {
  return along_u(side) ? ParamRange{e.a, e.b, fixed, fixed} : ParamRange{fixed, fixed, e.a, e.b};
}

void edge_points(const EdgeRef& e, double c, double d, std::vector<EdgePoint>& out) {
  out.clear();
  const EdgePoint first = nearest_point(e, c), last = nearest_point(e, d);
  out.push_back(first);
  for (int k = first.k + 1; k < last.k; ++k) out.push_back(EdgePoint{k, false});
  out.push_back(last);
}

int edge_intervals(const EdgeRef& e, double c, double d) {
  return std::max(1, nearest_point(e, d).k - nearest_point(e, c).k);
}

void split_edges(const PieceEdges& e, const ParamRange& r, bool split_u, double mid, int max_count,
                 PieceEdges& lo, PieceEdges& hi) {
  lo = hi = e;
  const int cut0 = split_u ? kSideV0 : kSideU0, cut1 = split_u ? kSideV1 : kSideU1;
  const double c = split_u ? r.u0 : r.v0, d = split_u ? r.u1 : r.v1;
  for (int side : {cut0, cut1}) {
    const bool keep = e[side].T > 0 && e[side].T <= max_count;
    if (!keep) {
      lo[side] = EdgeRef{c, mid, 0};
      hi[side] = EdgeRef{mid, d, 0};
    }
  }
  // The split line: a new edge shared by both halves.
  const double s0 = split_u ? r.v0 : r.u0, s1 = split_u ? r.v1 : r.u1;
  const EdgeRef line{s0, s1, 0};
  if (split_u) {
    lo[kSideU1] = line;
    hi[kSideU0] = line;
  } else {
    lo[kSideV1] = line;
    hi[kSideV0] = line;
  }
}

}  // namespace reyes
