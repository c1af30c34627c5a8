#pragma once
// Watertight dicing: the vertices along each side of a piece come from the edge of the split
// tree that side lies on, never from the piece, so the pieces on either side of an edge put
// their vertices at the same points whatever their sizes and dice rates (the idea of
// DiagSplit, Fisher et al. 2009, on REYES's rectangular splits).
//
// An edge is a parameter interval [a, b] along a side's direction at the side's fixed
// parameter, with a vertex count T decided from the edge alone (its length on screen): its
// lattice points are at a + (b - a) k / T. A piece's side is the edge or part of it, and
// its vertices are the lattice points on that part. Where a split cut the edge between two
// lattice points, the piece's corner there goes to the nearer of the two, as it does for the
// piece on the other side of the split: every vertex on an edge is then one of its lattice
// points, evaluated by the edge, so even displacement (a function of the vertex's values)
// moves the vertices of both sides alike.
#include <array>
#include <vector>

#include "common/geometry/shape.h"

namespace reyes {

struct EdgeRef {
  double a = 0, b = 1;  // the edge's interval along the side's direction
  int T = 0;            // lattice intervals; 0: not decided yet (a split line, a shape's side)
};

// Sides of a piece: v = v0 and v = v1 run along u, u = u0 and u = u1 along v.
enum Side { kSideV0 = 0, kSideV1 = 1, kSideU0 = 2, kSideU1 = 3 };
using PieceEdges = std::array<EdgeRef, 4>;

inline bool along_u(int side) { return side < 2; }

// The side's interval along its direction and its fixed parameter, in `r`.
inline void side_interval(const ParamRange& r, int side, double& c, double& d, double& fixed) {
  c = along_u(side) ? r.u0 : r.v0;
  d = along_u(side) ? r.u1 : r.v1;
  fixed = side == kSideV0 ? r.v0 : side == kSideV1 ? r.v1 : side == kSideU0 ? r.u0 : r.u1;
}

// The whole edge as a (degenerate) parameter range, for Shape::eval as one row of points:
// T x 0 intervals along u, or 0 x T along v.
ParamRange edge_range(const EdgeRef& e, int side, double fixed);

// Lattice point k's parameter (as Shape::eval places vertex k of the edge's range).
inline double lattice_param(const EdgeRef& e, int k) {
  return k == e.T ? e.b : e.a + (e.b - e.a) * (double(k) / e.T);
}

// A vertex of a side: lattice point k of its edge; `moved` when the side's end lies
// between lattice points and was moved to the nearer one.
struct EdgePoint {
  int k = 0;
  bool moved = false;
};

// The points of the part [c, d] of edge `e`, in order (both ends included; one point twice
// when the part lies within one lattice interval and both ends go to the same point).
void edge_points(const EdgeRef& e, double c, double d, std::vector<EdgePoint>& out);
// Their number of intervals, at least 1: the fewest micropolygons the side needs.
int edge_intervals(const EdgeRef& e, double c, double d);

// The sides of the two halves of a piece split at `mid` across u (`split_u`) or v. A cut
// side keeps its edge when its count is known and at most `max_count` (the halves share its
// lattice with the piece across it); an edge longer than that is cut in two new edges,
// which the piece across cuts the same way, being forced to split there too.
void split_edges(const PieceEdges& e, const ParamRange& r, bool split_u, double mid, int max_count,
                 PieceEdges& lo, PieceEdges& hi);

}  // namespace reyes
