#pragma once
// Triangulates a planar polygon with holes (ear clipping after bridging the holes into
// the outer loop). Used for concave polygons and GeneralPolygon holes.
#include <array>
#include <vector>

#include "common/core/math.h"

namespace reyes {

// loops[0] is the outer boundary, the rest are holes, already projected to 2D. Returns
// triangles as indices into the loops laid end to end. Zero-area input gives no triangles.
std::vector<std::array<int, 3>> triangulate(const std::vector<std::vector<glm::dvec2>>& loops);

// Projects 3D loops onto the plane most facing their Newell normal.
std::vector<std::vector<glm::dvec2>> project_loops(const std::vector<std::vector<DVec3>>& loops);

}  // namespace reyes
