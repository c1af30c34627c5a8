#include "common/reyes/stitch.h"

#include <array>

#include "common/reyes/dice.h"

namespace reyes {

namespace {

// A side vertex of the grid and the edge point it goes to: lattice point k of side `side`'s
// edge.
struct SideVertex {
  int side;
  int grid_index;
  int k;
};

int grid_index(int side, int i, int nu, int nv) {
  switch (side) {
    case kSideV0:
      return i;
    case kSideV1:
      return nv * (nu + 1) + i;
    case kSideU0:
      return i * (nu + 1);
    default:
      return i * (nu + 1) + nu;
  }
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

// Every side vertex of an nu x nv grid over `p`. The vertices that go to a side's end point
// (several, where the grid is finer than the edge) go where its corner goes, so both sides of
// a moved corner and both pieces beside it agree.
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
      out.push_back(SideVertex{src.side, grid_index(side, i, nu, nv), src.k});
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

Piece edge_piece(const Piece& p, int side) {
  double c, d, fixed;
  side_interval(p.range, side, c, d, fixed);
  Piece e = p;
  e.range = edge_range(p.edges[side], side, fixed);
  e.edges = PieceEdges{};
  return e;
}

}  // namespace

void stitch_grid(const Piece& piece, Grid& g) {
  std::array<Grid, 4> edge;
  for (int side = 0; side < 4; ++side) {
    const int T = piece.edges[side].T;
    if (T > 0)
      dice_vertices(edge_piece(piece, side), along_u(side) ? T : 0, along_u(side) ? 0 : T,
                    edge[side]);
  }
  for (const SideVertex& sv : side_vertices(piece, g.nu, g.nv)) set_vertex(g, edge[sv.side], sv);
}

void stitch_positions(const Piece& piece, const Shape& key, int nu, int nv, std::vector<Vec3>& P) {
  std::array<SurfaceSamples, 4> edge;
  for (int side = 0; side < 4; ++side) {
    const int T = piece.edges[side].T;
    if (T > 0)
      key.eval(edge_piece(piece, side).range, along_u(side) ? T : 0, along_u(side) ? 0 : T,
               edge[side]);
  }
  for (const SideVertex& sv : side_vertices(piece, nu, nv))
    set_from(P, static_cast<size_t>(sv.grid_index), edge[sv.side].P, sv.k);
}

}  // namespace reyes
