#pragma once
// Dices a piece into a grid: positions, derivatives, normals and every primitive
// variable at (nu+1) x (nv+1) vertices.
#include "common/reyes/grid.h"
#include "common/reyes/piece.h"

namespace reyes {

void dice(const Piece& piece, int nu, int nv, Grid& grid);

}  // namespace reyes
