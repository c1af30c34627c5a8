#pragma once
// Dices a piece into a grid: positions, derivatives, normals and every primitive
// variable at (nu+1) x (nv+1) vertices.
#include "common/reyes/grid.h"
#include "common/reyes/piece.h"
#include "common/scene/camera.h"

namespace reyes {

void dice(const Piece& piece, int nu, int nv, Grid& grid);

// For a moving primitive: raster positions of the same vertices at every time key
// (grid.raster_keys, grid.key_times). Shading stays at shutter open (key 0).
void dice_motion_keys(const Piece& piece, int nu, int nv, const Camera& camera, Grid& grid);

}  // namespace reyes
