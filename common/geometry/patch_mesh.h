#pragma once
// Patch and PatchMesh: bilinear and bicubic, any basis and step, periodic or not.
// Bicubic patches are converted to Bezier form so their control points bound them.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/shape.h"

namespace reyes {

struct Basis {
  std::array<double, 16> m{};  // P(t) = [t^3 t^2 t 1] * M * G, row-major
  int step = 3;
};

// bezier, b-spline, catmull-rom, hermite, power; nullopt for other names.
std::optional<Basis> standard_basis(const std::string& name);

struct PatchMeshSpec {
  bool bicubic = false;
  int nu = 2, nv = 2;
  bool uperiodic = false, vperiodic = false;
  Basis ubasis, vbasis;
};

std::vector<std::shared_ptr<Shape>> build_patch_mesh(const PatchMeshSpec& spec,
                                                     const ParamList& params,
                                                     const Mat4& camera_from_object,
                                                     bool flip_normal, const SourceLoc& loc,
                                                     const std::string& request);

}  // namespace reyes
