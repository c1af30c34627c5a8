#pragma once
// Polygon, GeneralPolygon, PointsPolygons and PointsGeneralPolygons, turned into shapes:
// a convex quad becomes one bilinear patch, every other polygon (concave, with holes, or
// not four-sided) is triangulated and each triangle becomes a patch with a collapsed corner.
#include <memory>
#include <vector>

#include "common/geometry/shape.h"

namespace reyes {

struct PolygonMeshTopology {
  std::vector<int> nloops;  // loops per polygon (outer + holes)
  std::vector<int> nverts;  // vertices per loop
  std::vector<int> verts;   // vertex indices per loop vertex
};

std::vector<std::shared_ptr<Shape>> build_polygon_mesh(const PolygonMeshTopology& topo,
                                                       const ParamList& params,
                                                       const Mat4& camera_from_object,
                                                       bool flip_normal, const SourceLoc& loc,
                                                       const std::string& request);

}  // namespace reyes
