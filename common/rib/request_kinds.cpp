#include "common/rib/request_kinds.h"

#include <set>

namespace reyes {

bool is_geometry_request(const std::string& name) {
  static const std::set<std::string> kinds = {"Sphere",
                                              "Cone",
                                              "Cylinder",
                                              "Hyperboloid",
                                              "Paraboloid",
                                              "Disk",
                                              "Torus",
                                              "Polygon",
                                              "GeneralPolygon",
                                              "PointsPolygons",
                                              "PointsGeneralPolygons",
                                              "Patch",
                                              "PatchMesh",
                                              "NuPatch",
                                              "SubdivisionMesh",
                                              "HierarchicalSubdivisionMesh",
                                              "Curves",
                                              "Points",
                                              "Geometry"};
  return kinds.count(name) > 0;
}

}  // namespace reyes
