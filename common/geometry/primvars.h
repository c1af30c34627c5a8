#pragma once
// Reads primitive variables from a parameter list, checks their counts against the
// primitive's storage classes, and picks the values one shape (patch or face) needs.
#include <array>
#include <string>
#include <vector>

#include "common/core/diagnostics.h"
#include "common/geometry/shape.h"
#include "common/rib/params.h"

namespace reyes {

struct ClassCounts {
  size_t uniform = 1, varying = 1, vertex = 1, facevarying = 1;
  size_t of(StorageClass c) const;
};

struct PrimVarInput {
  std::string name;
  ParamDecl decl;
  int components = 1;        // floats per item
  std::vector<double> data;  // camera space for point, vector and normal types
};

// Every parameter but the positions, checked and transformed. Throws SceneError naming the
// variable, its count and the count it needs.
std::vector<PrimVarInput> collect_primvars(const ParamList& params, const ClassCounts& counts,
                                           const Mat4& camera_from_object, const SourceLoc& loc,
                                           const std::string& request);

// "P" or "Pw" (divided by w) in camera space; throws if absent or not a multiple of 3/4.
std::vector<DVec3> collect_positions(const ParamList& params, const Mat4& camera_from_object,
                                     const SourceLoc& loc, const std::string& request);

// Indices that select one shape's values from each class.
struct CornerIndices {
  size_t uniform = 0;
  std::array<size_t, 4> varying{}, vertex{}, facevarying{};
};

// Constant and uniform variables become Constant; the others Bilinear over the corners.
ShapeVar pick_var(const PrimVarInput& in, const CornerIndices& idx);

}  // namespace reyes
