#pragma once
// A piece of a primitive: the primitive and the part of its parameter range still to be
// split or diced.
#include "common/geometry/shape.h"
#include "common/reyes/edge_lattice.h"
#include "common/scene/scene.h"

namespace reyes {

struct Piece {
  const ScenePrimitive* prim = nullptr;
  ParamRange range;
  int depth = 0;
  int eye_splits = 0;  // splits made because the piece straddled the eye plane
  int askers = 0;      // buckets that reach this piece (those that split its parent); 0: not known
  PieceEdges edges;    // the edges its sides lie on (a primitive's whole range: its own sides)
};

// A primitive's whole range, its sides its own edges.
inline Piece root_piece(const ScenePrimitive* prim) {
  Piece p;
  p.prim = prim;
  return p;
}

// The camera-space bound of a piece, grown by the displacement bound when
// the primitive really displaces.
inline Box3 piece_bound(const Piece& p) {
  Box3 b = p.prim->shape->bound(p.range);
  for (size_t k = 1; k < p.prim->keys.size(); ++k)
    b.extend(p.prim->keys[k]->bound(p.range));  // the whole motion
  const Attributes& a = *p.prim->attrs;
  if (a.displaces && a.displacement_bound > 0) b.pad(a.displacement_bound);
  return b;
}

}  // namespace reyes
