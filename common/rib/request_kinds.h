#pragma once
// Kinds of RIB request the scene builder treats alike under motion.
#include <string>

namespace reyes {

// Requests that make primitives from their own arguments alone, so a moving primitive is the
// request built again at each time key (under a moving transform, or each request of a
// motion block): the quadrics, polygons, patches, NURBS, subdivision meshes, curves, points
// and Geometry "teapot". Blobby is not among them: it polygonizes its field once and moves
// that mesh (rib/builder_blobby).
bool is_geometry_request(const std::string& name);

}  // namespace reyes
