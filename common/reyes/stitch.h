#pragma once
// Watertight dicing, the dicing side: after a piece is diced uniformly, the vertices on each
// of its sides are moved to the lattice points of the edge that side lies on
// (edge_lattice.h), taking every variable from the edge's own evaluation, so the pieces that
// share an edge put the same vertices on it, bit for bit, before and after displacement. Where
// there are more grid vertices along a side than edge points, neighbours collapse onto one point
// (micropolygons of no area, which the hider skips). Sides whose edge has no count (a shape that
// dices itself) are left alone.
#include <vector>

#include "common/reyes/grid.h"
#include "common/reyes/piece.h"

namespace reyes {

// Every variable of the grid's side vertices (P, derivatives, normals, u, v, s, t, Cs, Os and
// the primitive variables).
void stitch_grid(const Piece& piece, Grid& grid);

// Positions of a moving primitive's time key `key`, diced uniformly at nu x nv (P row-major).
void stitch_positions(const Piece& piece, const Shape& key, int nu, int nv, std::vector<Vec3>& P);

}  // namespace reyes
