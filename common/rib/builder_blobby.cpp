// SceneBuilder: Blobby. Its field (geometry/blobby_field) is polygonized once, here, in cells
// sized from ShadingRate at the nearest depth of its bound (cell_pixels), into polygons about
// as small as micropolygons, rendered one micropolygon each (geometry/blobby_mesh).
#include <algorithm>
#include <cmath>

#include "common/geometry/blobby_mesh.h"
#include "common/geometry/primvars.h"
#include "common/rib/scene_builder.h"
#include "common/rib/scene_builder_state.h"
#include "common/scene/camera.h"

namespace reyes {

namespace {

// Cell side in pixels for a blobby whose smallest leaf has a surface of radius R pixels. Each
// polygon is rendered as one micropolygon, and marching tetrahedra make polygons of 0.145
// cells^2 on average, so cells of 2.6 sqrt(ShadingRate) pixels make polygons of about
// ShadingRate pixels. Small leaves need finer cells to keep their silhouettes: chords of up to
// sqrt(3) cells c stray from a circle of radius R by 3 c^2 / (8 R), under 0.2 pixels for cells
// of 0.7 sqrt(R) (but not under a pixel).
double cell_pixels(double R, double rate) {
  return std::min(2.6 * std::sqrt(rate), std::max(1.0, 0.7 * std::sqrt(R)));
}

// Pixels per camera-space unit where `b` is nearest the eye (0 when none of it is visible).
double pixels_per_unit(const Box3& b, const Camera& cam) {
  if (b.hi.z < cam.near_clip() || b.lo.z > cam.far_clip()) return 0.0;
  const DVec3 o = cam.raster_from_camera(DVec3(0, 0, 1));
  const DVec3 x = cam.raster_from_camera(DVec3(1, 0, 1)) - o;
  const DVec3 y = cam.raster_from_camera(DVec3(0, 1, 1)) - o;
  const double at_one = std::max(std::hypot(x.x, x.y), std::hypot(y.x, y.y));
  return cam.perspective() ? at_one / std::max(b.lo.z, cam.near_clip()) : at_one;
}

// Vertex, varying and facevarying variables: one value per leaf, blended over the surface.
bool blended(const PrimVarInput& in) {
  return in.decl.cls != StorageClass::Constant && in.decl.cls != StorageClass::Uniform;
}

// One value per mesh vertex of a vertex or varying variable: the leaves' values weighted by
// their fields there (as PRMan blends them).
std::vector<float> blend(const PrimVarInput& in, const BlobbyMesh& m) {
  const size_t c = static_cast<size_t>(in.components);
  std::vector<float> out(m.P.size() * c, 0.0f);
  for (size_t v = 0; v < m.P.size(); ++v) {
    double sum = 0;
    std::vector<double> acc(c, 0.0);
    for (uint32_t w = m.weight_start[v]; w < m.weight_start[v + 1]; ++w) {
      const auto [leaf, f] = m.weights[w];
      if (!(f > 0)) continue;
      sum += f;
      for (size_t k = 0; k < c; ++k) acc[k] += f * in.data[leaf * c + k];
    }
    for (size_t k = 0; k < c; ++k)
      out[v * c + k] = static_cast<float>(sum > 0 ? acc[k] / sum : in.data[k]);
  }
  return out;
}

// A per-vertex variable of the mesh, as BlobbyQuads::own_var reads it.
ShapeVar vertex_var(const std::string& name, ParamType type, int components,
                    std::vector<float> data, const std::shared_ptr<const VarBasis>& items) {
  ShapeVar v;
  v.name = name;
  v.type = type;
  v.components = components;
  v.interp = VarInterp::Basis;
  v.basis = items;
  v.data = std::move(data);
  return v;
}

// The order of the splits over the mesh's polygons (batch_split_order of their centres).
// The time keys of a moving Blobby all take the first key's, so that their quads pair up.
std::vector<uint32_t> quad_order(const BlobbyMesh& m) {
  std::vector<DVec3> centres;
  centres.reserve(m.polygons.size());
  for (const std::array<int, 4>& q : m.polygons) {
    const int d = q[3] < 0 ? q[2] : q[3];
    centres.push_back(0.25 * (m.P[q[0]] + m.P[q[1]] + m.P[q[2]] + m.P[d]));
  }
  return batch_split_order(centres);
}

// The corners (0,0) (1,0) (0,1) (1,1) of each polygon's quad, in `order`.
// `mirror`: the transform flips handedness, which add_shapes undoes by negating dPdu x dPdv,
// so the loops are wound the other way.
std::vector<std::array<uint32_t, 4>> blobby_quads(const BlobbyMesh& m, bool mirror,
                                                  const std::vector<uint32_t>& order) {
  std::vector<std::array<uint32_t, 4>> quads(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    std::array<int, 4> q = m.polygons[order[k]];
    const int n = q[3] < 0 ? 3 : 4;
    if (mirror) std::reverse(q.begin(), q.begin() + n);
    const uint32_t a = q[0], b = q[1], c = q[2], d = n == 3 ? q[2] : q[3];
    quads[k] = {a, b, d, c};  // a triangle's last corner collapses onto c
  }
  return quads;
}

// The mesh as one shape: N follows Orientation; vertex and varying variables are blended.
std::shared_ptr<Shape> blobby_shape(const BlobbyMesh& m, const std::vector<PrimVarInput>& inputs,
                                    bool mirror, bool inside, const std::vector<uint32_t>& order) {
  std::vector<Vec3> P(m.P.begin(), m.P.end());
  auto shape = std::make_shared<BlobbyQuads>(std::move(P), blobby_quads(m, mirror, order));
  auto items = std::make_shared<BatchItems>(m.P.size(), 1);
  std::vector<float> N(m.N.size() * 3);
  for (size_t v = 0; v < m.N.size(); ++v)
    for (int k = 0; k < 3; ++k) N[v * 3 + k] = static_cast<float>(inside ? -m.N[v][k] : m.N[v][k]);
  shape->vars.push_back(vertex_var("N", ParamType::Normal, 3, std::move(N), items));
  for (const PrimVarInput& in : inputs) {
    if (blended(in))
      shape->vars.push_back(vertex_var(in.name, in.decl.type, in.components, blend(in, m), items));
    else
      shape->vars.push_back(pick_var(in, CornerIndices{}));
  }
  return shape;
}

// The mesh carried by a transform (camera space to camera space): positions, and normals by
// the inverse transpose.
BlobbyMesh moved(const BlobbyMesh& m, const Mat4& by) {
  BlobbyMesh out = m;
  const Mat4 inverse = glm::inverse(by);
  for (DVec3& p : out.P) p = transform_point(by, p);
  for (DVec3& n : out.N) {
    n = transform_normal(inverse, n);
    const double len = glm::length(n);
    if (len > 0) n /= len;
  }
  return out;
}

// Whether two fields have the same instructions (each one's opcode, operands and leaf): the
// time samples of one moving Blobby.
bool same_code(const BlobbyField& a, const BlobbyField& b) {
  if (a.code().size() != b.code().size() || a.leaves() != b.leaves()) return false;
  for (size_t i = 0; i < a.code().size(); ++i) {
    const BlobInstr &x = a.code()[i], &y = b.code()[i];
    if (x.op != y.op || x.args != y.args || x.leaf != y.leaf) return false;
  }
  return true;
}

// The mesh of field `from` moved onto the surface of `to` (a later time sample of the same
// Blobby): each vertex first goes where its leaves' own transforms take it (weighted by
// their fields there, so a blob that only moves is carried exactly), then a few Newton
// steps along the gradient put it on the 0.5 surface of `to`; normals come from that
// gradient. The polygons stay the first key's, as motion blur needs.
BlobbyMesh conformed(const BlobbyMesh& m, const BlobbyField& from, const BlobbyField& to) {
  std::vector<Mat4> carry(static_cast<size_t>(std::max(0, from.leaves())), Mat4(1.0));
  for (size_t i = 0; i < from.code().size(); ++i) {
    const BlobInstr& a = from.code()[i];
    if (a.leaf >= 0 && (a.op == kBlobEllipsoid || a.op == kBlobSegment))
      carry[a.leaf] = glm::inverse(to.code()[i].blob_from_camera) * a.blob_from_camera;
  }
  BlobbyMesh out = m;
  const double most_step = 4.0 * m.cell;  // a step past this would leave the vertex's region
  for (size_t v = 0; v < m.P.size(); ++v) {
    DVec3 guess(0.0);
    double sum = 0;
    for (uint32_t w = m.weight_start[v]; w < m.weight_start[v + 1]; ++w) {
      const auto [leaf, f] = m.weights[w];
      if (!(f > 0) || leaf < 0 || size_t(leaf) >= carry.size()) continue;
      guess += double(f) * transform_point(carry[leaf], m.P[v]);
      sum += f;
    }
    DVec3 p = sum > 0 ? guess / sum : m.P[v];
    DVec3 gradient(0.0);
    for (int it = 0; it < 4; ++it) {
      const BlobSample s = to.sample(p);
      gradient = s.gradient;
      const double g2 = glm::dot(gradient, gradient);
      if (!(g2 > 0)) break;
      DVec3 step = (s.value - 0.5) / g2 * gradient;
      const double len = glm::length(step);
      if (len > most_step) step *= most_step / len;
      p -= step;
    }
    out.P[v] = p;
    const double g = glm::length(gradient);
    if (g > 0) out.N[v] = -gradient / g;  // outward: against the gradient
  }
  return out;
}

std::vector<std::string> take_strings(const RibRequest& req, size_t index) {
  if (index >= req.args.size()) throw SceneError(req.loc, req.name, "expected the strings array");
  const RibValue& v = req.args[index];
  if (v.is_numeric() && v.size() == 0) return {};  // []
  if (v.is_numeric()) throw SceneError(req.loc, req.name, "expected the strings array");
  return v.as_strings();
}

// The field of `Blobby nleaf [code] [floats] [strings]`, in camera space.
BlobbyField read_field(const RibRequest& req, const Mat4& camera_from_object, int& nleaf) {
  const std::vector<int> n = take_ints(req, 0, "nleaf");
  if (n.size() != 1 || n[0] < 0)
    throw SceneError(req.loc, req.name, "nleaf must be one integer, not negative");
  nleaf = n[0];
  const std::vector<int> code = take_ints(req, 1, "code");
  if (req.args.size() < 3 || !req.args[2].is_numeric())
    throw SceneError(req.loc, req.name, "expected the floats array");
  return BlobbyField::parse(nleaf, code, req.args[2].as_numbers(), take_strings(req, 3),
                            camera_from_object, req.loc, req.name);
}

}  // namespace

void SceneBuilder::Blobby(const RibRequest& req) { motion_blobby({req}, {}); }

void SceneBuilder::motion_blobby(const std::vector<RibRequest>& reqs,
                                 const std::vector<float>& times) {
  const RibRequest& req = reqs[0];
  if (!st_->in_world) throw SceneError(req.loc, req.name, "geometry outside WorldBegin/WorldEnd");
  const auto& gs = st_->top();
  int nleaf = 0;
  std::vector<BlobbyField> fields;
  for (const RibRequest& r : reqs) {
    int n = 0;
    fields.push_back(read_field(r, gs.ctm, n));
    if (fields.size() == 1) nleaf = n;
    if (!same_code(fields.front(), fields.back()) || n != nleaf)
      throw SceneError(r.loc, r.name,
                       "the time samples of a moving Blobby must have the same code and leaves");
  }
  const BlobbyField& field = fields.front();
  ClassCounts counts;  // uniform: one for the whole blobby; the rest one per leaf
  counts.varying = counts.vertex = counts.facevarying = static_cast<size_t>(nleaf);
  const std::vector<PrimVarInput> inputs =
      collect_primvars(ParamList::parse(req, 4, st_->decls), counts, gs.ctm, req.loc, req.name);
  if (field.has_repeller())
    diag_.warn_once("blobby-repeller/" + req.loc.str(),
                    req.loc.str() +
                        ": Blobby: repelling ground planes (1003) are not "
                        "supported; they add no field");
  const double px = pixels_per_unit(field.bound(), Camera(st_->options));
  if (field.code().empty() || !(px > 0)) return;  // nothing, or nothing in the clipping range
  const double cell_px =
      cell_pixels(field.smallest_leaf() * px, std::max(1e-6, double(gs.attrs->shading_rate)));
  const int64_t max_cells = st_->options.limits.blobby_cells;
  const bool weights = reqs.size() > 1 || std::any_of(inputs.begin(), inputs.end(), blended);
  const BlobbyMesh mesh = polygonize_blobby(field, cell_px / px, max_cells, weights);
  if (mesh.wanted_cells > mesh.cells)
    diag_.warn_once("blobby-cells/" + req.loc.str(),
                    req.loc.str() + ": Blobby: cells of " + std::to_string(cell_px) +
                        " pixels would need " + std::to_string(mesh.wanted_cells) +
                        " cells, over limit \"blobbycells\" (" + std::to_string(max_cells) +
                        "; docs/LIMITS.md); polygonized in cells of " +
                        std::to_string(mesh.cell * px) + " pixels instead");
  if (mesh.polygons.empty()) return;
  const bool mirror = glm::determinant(gs.ctm) < 0, inside = gs.attrs->orientation_inside;
  const std::vector<uint32_t> order = quad_order(mesh);
  const std::shared_ptr<Shape> first = blobby_shape(mesh, inputs, mirror, inside, order);
  const size_t before = st_->primitives.size();
  add_shapes({first}, req);
  if (st_->primitives.size() != before + 1) return;
  // Every time key shares the polygons of the first: a motion block's fields move the first
  // key's mesh onto their own surfaces; a moving transform carries it.
  std::vector<BlobbyMesh> keys;
  std::vector<float> key_times = times;
  if (reqs.size() > 1) {
    for (size_t k = 1; k < fields.size(); ++k) keys.push_back(conformed(mesh, field, fields[k]));
  } else if (gs.ctm_keys.size() >= 2) {
    const Mat4 first_inverse = glm::inverse(gs.ctm_keys[0]);
    for (size_t k = 1; k < gs.ctm_keys.size(); ++k)
      keys.push_back(moved(mesh, gs.ctm_keys[k] * first_inverse));
    key_times = gs.ctm_times;
  }
  if (keys.empty()) return;
  ScenePrimitive& p = st_->primitives.back();
  p.keys.push_back(first);
  for (const BlobbyMesh& m : keys) {
    std::shared_ptr<Shape> key = blobby_shape(m, inputs, mirror, inside, order);
    key->flip_normal = first->flip_normal;
    p.keys.push_back(key);
  }
  p.times = key_times;
}

}  // namespace reyes
