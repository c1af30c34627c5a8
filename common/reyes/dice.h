#pragma once
// Dices a piece into a grid: positions, derivatives, normals and every primitive
// variable at (nu+1) x (nv+1) vertices.
#include "common/reyes/grid.h"
#include "common/reyes/piece.h"
#include "common/scene/camera.h"

namespace reyes {

// The vertices on the piece's sides are its edges' (stitch.h), so neighbours meet.
void dice(const Piece& piece, int nu, int nv, Grid& grid);

// Uniformly over the piece's range, its sides as they fall.
void dice_uniform(const Piece& piece, int nu, int nv, Grid& grid);
// The same without Shape::keep_mask (the vertices only: an edge's, for stitching).
void dice_vertices(const Piece& piece, int nu, int nv, Grid& grid);

// For a moving primitive: raster positions of the same vertices at every time key
// (grid.raster_keys, grid.key_times). Shading stays at shutter open (key 0).
void dice_motion_keys(const Piece& piece, int nu, int nv, const Camera& camera, Grid& grid);

}  // namespace reyes
