#pragma once
// Decides what to do with a piece: cull, split in u or v, or dice at nu x nv. Depends on
// the piece and the camera only, never on the bucket that asks, so every bucket makes the
// same micropolygons. The vertex count of each edge a piece's sides lie on is decided from
// the edge alone (edge_lattice.h), so both pieces that share it count the same; a piece is
// diced at least that finely along it, and one whose edge needs more vertices than a grid
// holds is split across that edge (the piece across it is too).
#include "common/core/box.h"
#include "common/reyes/piece.h"
#include "common/scene/camera.h"
#include "common/scene/options.h"

namespace reyes {

enum class TessAction { Cull, SplitU, SplitV, Dice };

struct TessDecision {
  TessAction action = TessAction::Cull;
  int nu = 0, nv = 0;
  double split_at = 0;         // SplitU, SplitV: the parameter (u or v) of the split line
  bool eye_split = false;      // split because the piece straddles the eye plane
  bool eye_culled = false;     // culled after "eyesplits" splits at the eye plane
  bool depth_clamped = false;  // diced coarse because "splitdepth" was reached
  // The piece's edges with every vertex count decided (Dice and splits after it; an eye
  // split or a shape that dices itself leaves them as they were).
  PieceEdges edges;
};

TessDecision decide(const Piece& piece, const Box3& camera_bound, const Camera& camera,
                    const Limits& limits);

}  // namespace reyes
