#include "common/geometry/polygon_mesh.h"

#include "common/geometry/bilinear_patch.h"
#include "common/geometry/primvars.h"
#include "common/geometry/triangulate.h"

namespace reyes {

namespace {

struct Corner {
  int vertex;  // index into P and vertex/varying data
  size_t fv;   // facevarying index
};

bool convex_quad(const std::vector<glm::dvec2>& q) {
  double sign = 0;
  for (int i = 0; i < 4; ++i) {
    const auto &a = q[i], &b = q[(i + 1) % 4], &c = q[(i + 2) % 4];
    double cr = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    if (cr == 0) return false;
    if (sign == 0)
      sign = cr;
    else if ((cr > 0) != (sign > 0))
      return false;
  }
  return true;
}

std::shared_ptr<Shape> make_face(const std::vector<DVec3>& P, const std::array<Corner, 4>& c,
                                 size_t face, const std::vector<PrimVarInput>& inputs,
                                 bool flip_normal) {
  auto shape = std::make_shared<BilinearPatch>(
      std::array<DVec3, 4>{P[c[0].vertex], P[c[1].vertex], P[c[2].vertex], P[c[3].vertex]},
      "Polygon");
  CornerIndices idx;
  idx.uniform = face;
  for (int k = 0; k < 4; ++k) {
    idx.varying[k] = idx.vertex[k] = static_cast<size_t>(c[k].vertex);
    idx.facevarying[k] = c[k].fv;
  }
  for (const PrimVarInput& in : inputs) shape->vars.push_back(pick_var(in, idx));
  shape->flip_normal = flip_normal;
  return shape;
}

}  // namespace

std::vector<std::shared_ptr<Shape>> build_polygon_mesh(const PolygonMeshTopology& topo,
                                                       const ParamList& params,
                                                       const Mat4& camera_from_object,
                                                       bool flip_normal, const SourceLoc& loc,
                                                       const std::string& request) {
  std::vector<DVec3> P = collect_positions(params, camera_from_object, loc, request);
  size_t loop_total = 0, vert_total = 0;
  for (int n : topo.nloops) {
    if (n < 1) throw SceneError(loc, request, "a polygon has " + std::to_string(n) + " loops");
    loop_total += static_cast<size_t>(n);
  }
  if (loop_total != topo.nverts.size())
    throw SceneError(loc, request,
                     "loop counts add up to " + std::to_string(loop_total) + " but " +
                         std::to_string(topo.nverts.size()) + " are given");
  for (int n : topo.nverts) {
    if (n < 0) throw SceneError(loc, request, "negative vertex count");
    vert_total += static_cast<size_t>(n);
  }
  if (vert_total != topo.verts.size())
    throw SceneError(loc, request,
                     "vertex counts add up to " + std::to_string(vert_total) + " but " +
                         std::to_string(topo.verts.size()) + " indices are given");
  for (int v : topo.verts)
    if (v < 0 || static_cast<size_t>(v) >= P.size())
      throw SceneError(loc, request,
                       "vertex index " + std::to_string(v) + " out of range (" +
                           std::to_string(P.size()) + " points)");
  ClassCounts counts;
  counts.uniform = topo.nloops.size();
  counts.varying = counts.vertex = P.size();
  counts.facevarying = vert_total;
  std::vector<PrimVarInput> inputs =
      collect_primvars(params, counts, camera_from_object, loc, request);

  std::vector<std::shared_ptr<Shape>> shapes;
  size_t loop_i = 0, vert_i = 0;
  for (size_t face = 0; face < topo.nloops.size(); ++face) {
    std::vector<Corner> corners;
    std::vector<std::vector<DVec3>> loops3;
    for (int l = 0; l < topo.nloops[face]; ++l, ++loop_i) {
      std::vector<DVec3> loop;
      for (int k = 0; k < topo.nverts[loop_i]; ++k, ++vert_i) {
        corners.push_back({topo.verts[vert_i], vert_i});
        loop.push_back(P[topo.verts[vert_i]]);
      }
      loops3.push_back(std::move(loop));
    }
    if (loops3[0].size() < 3) continue;  // a point or a line has no area
    auto loops2 = project_loops(loops3);
    if (loops3.size() == 1 && loops3[0].size() == 4 && convex_quad(loops2[0])) {
      shapes.push_back(make_face(P, {corners[0], corners[1], corners[3], corners[2]}, face, inputs,
                                 flip_normal));
      continue;
    }
    for (const auto& tri : triangulate(loops2))
      shapes.push_back(
          make_face(P, {corners[tri[0]], corners[tri[1]], corners[tri[2]], corners[tri[2]]}, face,
                    inputs, flip_normal));
  }
  return shapes;
}

}  // namespace reyes
