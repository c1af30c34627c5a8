#include "common/reyes/stitch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "common/reyes/dice.h"

namespace reyes {

namespace {

// A side vertex of the grid that moves and the edge point it goes to: lattice point k of
// side `side`'s edge.
struct SideVertex {
  int side;
  int grid_index;
  int k;
};

// Grid vertex (i, j) of side `side`'s i-th vertex.
std::pair<int, int> grid_vertex(int side, int i, int nu, int nv) {
  switch (side) {
    case kSideV0:
      return {i, 0};
    case kSideV1:
      return {i, nv};
    case kSideU0:
      return {0, i};
    default:
      return {nu, i};
  }
}

// Whether lattice point k of side s's edge is where grid vertex (i, j) already is (to
// rounding: the uniform grid's parameter and the lattice's are computed differently).
bool already_there(const Piece& p, int s, int k, int i, int j, int nu, int nv) {
  const double x = lattice_param(p.edges[s], k);
  double c, d, fixed;
  side_interval(p.range, s, c, d, fixed);
  const double tol = 1e-12 * std::max(1.0, std::abs(d - c));
  const double u = p.range.u_at(i, nu), v = p.range.v_at(j, nv);
  return along_u(s) ? std::abs(x - u) <= tol && std::abs(fixed - v) <= tol
                    : std::abs(x - v) <= tol && std::abs(fixed - u) <= tol;
}

struct Source {
  int side = -1;
  int k = 0;
};

// Where a corner of the piece goes: where the side whose edge it lies between lattice points
// moved it (the piece across that edge has no vertex there; the sibling beyond the split
// does the same), else to its point on the side along u. The corner of sides (along_u,
// along_v), given their points at that end.
Source corner_source(int su, const EdgePoint* pu, int sv, const EdgePoint* pv) {
  if (pu && pu->moved) return Source{su, pu->k};
  if (pv && pv->moved) return Source{sv, pv->k};
  if (pu) return Source{su, pu->k};
  if (pv) return Source{sv, pv->k};
  return Source{};
}

// Every side vertex of an nu x nv grid over `p` that is not already at its edge point. The
// vertices that go to a side's end point (several, where the grid is finer than the edge) go
// where its corner goes, so both sides of a moved corner and both pieces beside it agree.
std::vector<SideVertex> side_vertices(const Piece& p, int nu, int nv) {
  std::array<std::vector<EdgePoint>, 4> pts;
  for (int side = 0; side < 4; ++side) {
    const EdgeRef& e = p.edges[side];
    if (e.T <= 0) continue;
    double c, d, fixed;
    side_interval(p.range, side, c, d, fixed);
    edge_points(e, c, d, pts[side]);
  }
  auto end_of = [&](int side, bool last) -> const EdgePoint* {
    if (pts[side].empty()) return nullptr;
    return last ? &pts[side].back() : &pts[side].front();
  };
  // Corners (u0, v0), (u1, v0), (u0, v1), (u1, v1).
  const std::array<Source, 4> corner = {
      corner_source(kSideV0, end_of(kSideV0, false), kSideU0, end_of(kSideU0, false)),
      corner_source(kSideV0, end_of(kSideV0, true), kSideU1, end_of(kSideU1, false)),
      corner_source(kSideV1, end_of(kSideV1, false), kSideU0, end_of(kSideU0, true)),
      corner_source(kSideV1, end_of(kSideV1, true), kSideU1, end_of(kSideU1, true))};
  const int first_corner[4] = {0, 2, 0, 1}, last_corner[4] = {1, 3, 2, 3};
  std::vector<SideVertex> out;
  for (int side = 0; side < 4; ++side) {
    if (pts[side].empty()) continue;
    const int n = along_u(side) ? nu : nv, m = static_cast<int>(pts[side].size()) - 1;
    for (int i = 0; i <= n; ++i) {
      const int j = (2 * i * m + n) / (2 * n);  // the nearest point, ends to ends
      const bool first = i == 0 || (i < n && j == 0), last = !first && j == m;
      const Source src = first  ? corner[first_corner[side]]
                         : last ? corner[last_corner[side]]
                                : Source{side, pts[side][j].k};
      const auto [gi, gj] = grid_vertex(side, i, nu, nv);
      if (!already_there(p, src.side, src.k, gi, gj, nu, nv))
        out.push_back(SideVertex{src.side, gj * (nu + 1) + gi, src.k});
    }
  }
  return out;
}

// The edge is evaluated as one row (T x 0 intervals, or 0 x T): point k is vertex k.
template <class T>
void set_from(std::vector<T>& dst, size_t di, const std::vector<T>& src, int k, int comps = 1) {
  for (int c = 0; c < comps; ++c) dst[di * comps + c] = src[size_t(k) * comps + c];
}

void set_vertex(Grid& g, const Grid& e, const SideVertex& sv) {
  const size_t di = static_cast<size_t>(sv.grid_index);
  for (auto member : {&Grid::P, &Grid::dPdu, &Grid::dPdv}) set_from(g.*member, di, e.*member, sv.k);
  for (auto member : {&Grid::Ng, &Grid::N}) {
    // A pole or collapsed edge has no normal of its own along the edge: keep the grid's
    // (taken from a neighbour inside it).
    const Vec3 kept = (g.*member)[di];
    set_from(g.*member, di, e.*member, sv.k);
    if (glm::dot((g.*member)[di], (g.*member)[di]) == 0.0f) (g.*member)[di] = kept;
  }
  for (auto member : {&Grid::u, &Grid::v, &Grid::s, &Grid::t})
    set_from(g.*member, di, e.*member, sv.k);
  if (!g.Cs.uniform) set_from(g.Cs.data, di, e.Cs.data, sv.k);
  if (!g.Os.uniform) set_from(g.Os.data, di, e.Os.data, sv.k);
  for (size_t k = 0; k < g.user.size(); ++k)
    if (!g.user[k].uniform)
      set_from(g.user[k].data, di, e.user[k].data, sv.k, g.user[k].components);
}

// The lattice points k0..k1 of side s's edge, as a (degenerate) range of k1 - k0 intervals.
ParamRange lattice_span(const Piece& p, int side, int k0, int k1) {
  double c, d, fixed;
  side_interval(p.range, side, c, d, fixed);
  const EdgeRef& e = p.edges[side];
  EdgeRef span{lattice_param(e, k0), lattice_param(e, k1), k1 - k0};
  return edge_range(span, side, fixed);
}

// The lattice points each side's moving vertices need: first and last (first > last: none).
std::array<std::pair<int, int>, 4> spans_needed(const std::vector<SideVertex>& moves) {
  std::array<std::pair<int, int>, 4> span;
  span.fill({1 << 30, -1});
  for (const SideVertex& sv : moves) {
    span[sv.side].first = std::min(span[sv.side].first, sv.k);
    span[sv.side].second = std::max(span[sv.side].second, sv.k);
  }
  return span;
}

int span_nu(int side, std::pair<int, int> s) { return along_u(side) ? s.second - s.first : 0; }
int span_nv(int side, std::pair<int, int> s) { return along_u(side) ? 0 : s.second - s.first; }

}  // namespace

void stitch_grid(const Piece& piece, Grid& g) {
  const std::vector<SideVertex> moves = side_vertices(piece, g.nu, g.nv);
  if (moves.empty()) return;
  const auto span = spans_needed(moves);
  std::array<Grid, 4> edge;
  for (int side = 0; side < 4; ++side) {
    if (span[side].first > span[side].second) continue;
    Piece e = piece;
    e.range = lattice_span(piece, side, span[side].first, span[side].second);
    e.edges = PieceEdges{};
    dice_vertices(e, span_nu(side, span[side]), span_nv(side, span[side]), edge[side]);
  }
  for (SideVertex sv : moves) {
    sv.k -= span[sv.side].first;
    set_vertex(g, edge[sv.side], sv);
  }
}

void stitch_positions(const Piece& piece, const Shape& key, int nu, int nv, std::vector<Vec3>& P) {
  const std::vector<SideVertex> moves = side_vertices(piece, nu, nv);
  if (moves.empty()) return;
  const auto span = spans_needed(moves);
  std::array<SurfaceSamples, 4> edge;
  for (int side = 0; side < 4; ++side)
    if (span[side].first <= span[side].second)
      key.eval(lattice_span(piece, side, span[side].first, span[side].second),
               span_nu(side, span[side]), span_nv(side, span[side]), edge[side]);
  for (const SideVertex& sv : moves)
    set_from(P, static_cast<size_t>(sv.grid_index), edge[sv.side].P, sv.k - span[sv.side].first);
}

}  // namespace reyes
