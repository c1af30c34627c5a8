// SceneBuilder: geometric primitives become shapes in camera space.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/geometry/patch_mesh.h"
#include "common/geometry/polygon_mesh.h"
#include "common/geometry/primvars.h"
#include "common/geometry/quadric.h"
#include "common/rib/scene_builder.h"
#include "common/rib/scene_builder_state.h"

namespace reyes {

// The name of the first part of a shape that holds NaN or Inf (positions after
// transformation, or a primitive variable), or null when all is finite.
static const char* nonfinite_part(const Shape& s) {
  // Positions are evaluated in single precision: beyond its range they are Inf.
  const Box3 b = s.bound(ParamRange{});
  constexpr double kMax = std::numeric_limits<float>::max();
  if (!b.finite() || std::max({-b.lo.x, -b.lo.y, -b.lo.z, b.hi.x, b.hi.y, b.hi.z}) > kMax)
    return "P";
  for (const ShapeVar& v : s.vars)
    for (float x : v.data)
      if (!std::isfinite(x)) return v.name.c_str();
  return nullptr;
}

bool SceneBuilder::drop_if_nonfinite(const Shape& s, const RibRequest& req) {
  const char* part = nonfinite_part(s);
  if (!part) return false;
  diag_.warn_once("nonfinite/" + req.loc.str() + "/" + part,
                  req.loc.str() + ": " + req.name + ": \"" + part +
                      "\" holds NaN or Inf (after transformation); the primitive is dropped");
  return true;
}

void SceneBuilder::add_shapes(const std::vector<std::shared_ptr<Shape>>& shapes,
                              const RibRequest& req) {
  if (st_->capture) {  // a time sample of a moving primitive: motion_geometry combines them
    st_->capture->insert(st_->capture->end(), shapes.begin(), shapes.end());
    return;
  }
  const auto& gs = st_->top();
  if (!st_->open_solids.empty() && !gs.attrs->solid_leaf)
    diag_.warn_once("solid/loose/" + req.loc.str(),
                    req.loc.str() + ": " + req.name +
                        " inside a solid block but outside any SolidBegin \"primitive\": "
                        "rendered as ordinary geometry, not part of the solid");
  bool flip = gs.attrs->orientation_inside != (glm::determinant(gs.ctm) < 0);
  static const std::set<std::string> kParametric = {
      "Sphere", "Cone",  "Cylinder", "Hyperboloid", "Paraboloid",
      "Disk",   "Torus", "Patch",    "PatchMesh",   "NuPatch"};
  const bool parametric = kParametric.count(req.name) != 0;
  std::shared_ptr<const Attributes> attrs = gs.attrs;
  const auto placed = std::make_shared<const Mat4>(gs.ctm);
  auto& prims = st_->primitives;
  if (prims.capacity() < prims.size() + shapes.size())  // a mesh's patches at once, amortized
    prims.reserve(std::max(prims.size() + shapes.size(), 2 * prims.capacity()));
  for (const auto& s : shapes) {
    if (drop_if_nonfinite(*s, req)) continue;
    s->flip_normal = flip;
    s->parametric = parametric;
    ScenePrimitive p;
    p.shape = s;
    p.attrs = attrs;
    p.maybe_transparent = attrs->maybe_transparent();
    p.loc = req.loc;
    p.camera_from_object = placed;
    for (const ShapeVar& v : s->vars)
      if (v.name == "Os") p.maybe_transparent = true;
    // A solid's surfaces are kept or dropped per sample by the A-buffer (solids.h).
    if (attrs->solid_leaf) p.maybe_transparent = true;
    st_->primitives.push_back(std::move(p));
  }
}

void SceneBuilder::Quadric(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  QuadricParams q;
  std::vector<double> n;
  size_t next = 0;
  const std::string& k = req.name;
  if (k == "Sphere" || k == "Cylinder" || k == "Paraboloid") {
    next = take_numbers(req, 0, 4, n);
    q.kind = k == "Sphere"     ? QuadricKind::Sphere
             : k == "Cylinder" ? QuadricKind::Cylinder
                               : QuadricKind::Paraboloid;
    q.a = n[0], q.b = n[1], q.c = n[2], q.thetamax = n[3];
  } else if (k == "Cone" || k == "Disk") {
    next = take_numbers(req, 0, 3, n);
    q.kind = k == "Cone" ? QuadricKind::Cone : QuadricKind::Disk;
    q.a = n[0], q.b = n[1], q.thetamax = n[2];
  } else if (k == "Hyperboloid") {
    next = take_numbers(req, 0, 7, n);
    q.kind = QuadricKind::Hyperboloid;
    q.p1 = DVec3(n[0], n[1], n[2]);
    q.p2 = DVec3(n[3], n[4], n[5]);
    q.thetamax = n[6];
  } else {
    next = take_numbers(req, 0, 5, n);
    q.kind = QuadricKind::Torus;
    q.a = n[0], q.b = n[1], q.c = n[2], q.d = n[3], q.thetamax = n[4];
  }
  ParamList p = ParamList::parse(req, next, st_->decls);
  ClassCounts counts;
  counts.varying = counts.vertex = counts.facevarying = 4;
  const Mat4& ctm = st_->top().ctm;
  auto inputs = collect_primvars(p, counts, ctm, req.loc, req.name);
  if (q.thetamax == 0.0) return;  // zero sweep: no surface
  auto shape = std::make_shared<QuadricShape>(q, ctm);
  CornerIndices idx;
  idx.varying = idx.vertex = idx.facevarying = {0, 1, 2, 3};
  for (const auto& in : inputs) shape->vars.push_back(pick_var(in, idx));
  add_shapes({shape}, req);
}

void SceneBuilder::Polygon(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  ParamList p = ParamList::parse(req, 0, st_->decls);
  const Param* P = p.find("P");
  if (!P) P = p.find("Pw");
  if (!P) throw SceneError(req.loc, req.name, "no \"P\" given");
  int n = static_cast<int>(P->nums.size() / (P->name == "Pw" ? 4 : 3));
  PolygonMeshTopology topo;
  topo.nloops = {1};
  topo.nverts = {n};
  for (int i = 0; i < n; ++i) topo.verts.push_back(i);
  add_shapes(build_polygon_mesh(topo, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::GeneralPolygon(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  PolygonMeshTopology topo;
  topo.nverts = take_ints(req, 0, "nvertices");
  topo.nloops = {static_cast<int>(topo.nverts.size())};
  ParamList p = ParamList::parse(req, 1, st_->decls);
  // The loops index P in order: their counts must add up to the points given.
  const Param* P = p.find("P");
  if (!P) P = p.find("Pw");
  if (!P) throw SceneError(req.loc, req.name, "no \"P\" given");
  const long long points = static_cast<long long>(P->nums.size() / (P->name == "Pw" ? 4 : 3));
  long long total = 0;
  for (int v : topo.nverts) {
    if (v < 0) throw SceneError(req.loc, req.name, "a loop has a negative vertex count");
    total += v;
  }
  if (total != points)
    throw SceneError(req.loc, req.name,
                     "loop vertex counts add up to " + std::to_string(total) + " but \"" + P->name +
                         "\" holds " + std::to_string(points) + " points");
  for (long long i = 0; i < total; ++i) topo.verts.push_back(static_cast<int>(i));
  add_shapes(build_polygon_mesh(topo, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::PointsPolygons(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  PolygonMeshTopology topo;
  topo.nverts = take_ints(req, 0, "nvertices");
  topo.verts = take_ints(req, 1, "vertices");
  topo.nloops.assign(topo.nverts.size(), 1);
  ParamList p = ParamList::parse(req, 2, st_->decls);
  add_shapes(build_polygon_mesh(topo, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::PointsGeneralPolygons(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  PolygonMeshTopology topo;
  topo.nloops = take_ints(req, 0, "nloops");
  topo.nverts = take_ints(req, 1, "nvertices");
  topo.verts = take_ints(req, 2, "vertices");
  ParamList p = ParamList::parse(req, 3, st_->decls);
  add_shapes(build_polygon_mesh(topo, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::Patch(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  std::string type = take_string(req, 0, "patch type");
  PatchMeshSpec spec;
  if (type == "bilinear")
    spec.nu = spec.nv = 2;
  else if (type == "bicubic")
    spec.bicubic = true, spec.nu = spec.nv = 4;
  else
    throw SceneError(req.loc, req.name, "type must be \"bilinear\" or \"bicubic\"");
  spec.ubasis = st_->top().attrs->ubasis;
  spec.vbasis = st_->top().attrs->vbasis;
  ParamList p = ParamList::parse(req, 1, st_->decls);
  add_shapes(build_patch_mesh(spec, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::PatchMesh(const RibRequest& req) {
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  std::string type = take_string(req, 0, "patch type");
  PatchMeshSpec spec;
  if (type == "bicubic")
    spec.bicubic = true;
  else if (type != "bilinear")
    throw SceneError(req.loc, req.name, "type must be \"bilinear\" or \"bicubic\"");
  std::vector<double> n;
  take_numbers(req, 1, 1, n);
  spec.nu = static_cast<int>(n[0]);
  std::string uwrap = take_string(req, 2, "uwrap");
  take_numbers(req, 3, 1, n);
  spec.nv = static_cast<int>(n[0]);
  std::string vwrap = take_string(req, 4, "vwrap");
  auto wrap = [&](const std::string& w) {
    if (w == "periodic") return true;
    if (w == "nonperiodic") return false;
    throw SceneError(req.loc, req.name, "wrap must be \"periodic\" or \"nonperiodic\"");
  };
  spec.uperiodic = wrap(uwrap);
  spec.vperiodic = wrap(vwrap);
  spec.ubasis = st_->top().attrs->ubasis;
  spec.vbasis = st_->top().attrs->vbasis;
  ParamList p = ParamList::parse(req, 5, st_->decls);
  add_shapes(build_patch_mesh(spec, p, st_->top().ctm, false, req.loc, req.name), req);
}

void SceneBuilder::Procedural(const RibRequest& req) {
  std::string kind = take_string(req, 0, "procedural type");
  if (kind == "DelayedReadArchive") {
    if (req.args.size() < 2 || req.args[1].as_strings().empty())
      throw SceneError(req.loc, req.name, "DelayedReadArchive needs [\"file\"]");
    RibRequest ra;
    ra.name = "ReadArchive";
    ra.loc = req.loc;
    RibValue v;
    v.kind = RibValue::Kind::String;
    v.string = req.args[1].as_strings()[0];
    ra.args.push_back(v);
    AttributeBegin(ra);
    ReadArchive(ra);
    AttributeEnd(ra);
    return;
  }
  if (kind == "RunProgram" || kind == "DynamicLoad") {
    diag_.warn_once("procedural/" + kind,
                    req.loc.str() + ": Procedural \"" + kind +
                        "\" refused: scenes may not run programs or load code; ignored");
    return;
  }
  diag_.warn_once("procedural/" + kind,
                  req.loc.str() + ": Procedural \"" + kind + "\" is not supported; ignored");
}

}  // namespace reyes
