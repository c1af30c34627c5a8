#pragma once
// Decides what to do with a piece: cull, split in u or v, or dice at nu x nv. Depends on
// the piece and the camera only, never on the bucket that asks, so every bucket makes the
// same micropolygons.
#include "common/core/box.h"
#include "common/reyes/piece.h"
#include "common/scene/camera.h"
#include "common/scene/options.h"

namespace reyes {

enum class TessAction { Cull, SplitU, SplitV, Dice };

struct TessDecision {
  TessAction action = TessAction::Cull;
  int nu = 0, nv = 0;
  bool eye_split = false;      // split because the piece straddles the eye plane
  bool eye_culled = false;     // culled after "eyesplits" splits at the eye plane
  bool depth_clamped = false;  // diced coarse because "splitdepth" was reached
};

TessDecision decide(const Piece& piece, const Box3& camera_bound, const Camera& camera,
                    const Limits& limits);

}  // namespace reyes
