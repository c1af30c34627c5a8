#include "common/geometry/points.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "common/geometry/primvars.h"

namespace reyes {

namespace {

const PrimVarInput* find_input(const std::vector<PrimVarInput>& in, const char* name) {
  for (const PrimVarInput& p : in)
    if (p.name == name) return &p;
  return nullptr;
}

// Radii in storage order, camera-space lengths.
std::vector<float> point_radii(const std::vector<PrimVarInput>& inputs,
                               const std::vector<uint32_t>& order, double scale,
                               const SourceLoc& loc, const std::string& request) {
  const PrimVarInput* w = find_input(inputs, "width");
  if (!w) w = find_input(inputs, "constantwidth");
  if (w)
    for (double x : w->data)
      if (!(x >= 0.0) || !std::isfinite(x))
        throw SceneError(loc, request,
                         "\"" + w->name + "\" holds " + std::to_string(x) +
                             "; widths must be finite and not negative");
  std::vector<float> r(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const double width = !w ? 1.0 : w->data.size() == 1 ? w->data[0] : w->data[order[k]];
    r[k] = static_cast<float>(0.5 * width * scale);
  }
  return r;
}

// A variable of the request as the shape stores it: constant once, the rest per point.
ShapeVar point_var(const PrimVarInput& in, const std::vector<uint32_t>& order,
                   const std::shared_ptr<const VarBasis>& items) {
  ShapeVar v;
  v.name = in.name;
  v.type = in.decl.type;
  v.components = in.components;
  const size_t c = static_cast<size_t>(in.components);
  if (in.decl.cls == StorageClass::Constant) {
    v.interp = VarInterp::Constant;
    v.data.assign(in.data.begin(), in.data.begin() + c);
    return v;
  }
  v.interp = VarInterp::Basis;
  v.basis = items;
  v.data.resize(order.size() * c);
  for (size_t k = 0; k < order.size(); ++k)
    for (size_t m = 0; m < c; ++m)
      v.data[k * c + m] = static_cast<float>(in.data[order[k] * c + m]);
  return v;
}

// Each disk's unit normal in storage order (camera space, as collect_primvars put "N"), or
// none when the request gives no N. A zero N stays zero: that disk faces the camera.
std::vector<Vec3> disk_normals(const std::vector<PrimVarInput>& inputs,
                               const std::vector<uint32_t>& order) {
  const PrimVarInput* n = find_input(inputs, "N");
  if (!n || n->components != 3) return {};
  const bool one = n->decl.cls == StorageClass::Constant;
  std::vector<Vec3> out(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = one ? 0 : size_t(order[k]) * 3;
    const DVec3 v(n->data[i], n->data[i + 1], n->data[i + 2]);
    const double len = glm::length(v);
    out[k] = len > 0.0 && std::isfinite(len) ? Vec3(v / len) : Vec3(0.0f);
  }
  return out;
}

}  // namespace

PointsShape::PointsShape(std::vector<Vec3> P, std::vector<float> radius, std::vector<Vec3> normal)
    : ItemBatch(P.size()),
      P_(std::move(P)),
      radius_(std::move(radius)),
      normal_(std::move(normal)) {
  build_bounds();
}

void PointsShape::axes(size_t k, Vec3& a, Vec3& b) const {
  a = b = Vec3(0.0f);
  if (normal_.empty()) return;
  const DVec3 n(normal_[k]);
  if (!(glm::dot(n, n) > 0.0)) return;
  // Any axis perpendicular to n, then the one that makes (a, b, n) right-handed.
  const DVec3 helper = std::abs(n.x) < 0.6 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
  const DVec3 da = glm::normalize(glm::cross(helper, n));
  a = Vec3(da * double(radius_[k]));
  b = Vec3(glm::cross(n, da) * double(radius_[k]));
}

Box3 PointsShape::item_box(size_t k) const {
  // A disk of radius r with unit normal n reaches r sqrt(1 - n_i^2) along axis i; facing the
  // camera it lies in the plane z = P.z: no depth extent.
  DVec3 e(radius_[k], radius_[k], 0.0);
  Vec3 a, b;
  axes(k, a, b);
  if (a != Vec3(0.0f)) {
    const DVec3 n = glm::normalize(DVec3(normal_[k]));
    for (int i = 0; i < 3; ++i) e[i] = radius_[k] * std::sqrt(std::max(0.0, 1.0 - n[i] * n[i]));
  }
  const DVec3 c(P_[k]);
  Box3 box;
  box.lo = c - e;
  box.hi = c + e;
  return box;
}

void PointsShape::eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const {
  const size_t n = P_.size(), k0 = first(r);
  const int w = nu + 1, size = w * (nv + 1);
  out.P.resize(size);
  out.dPdu.resize(size);
  out.dPdv.resize(size);
  // dPdu x dPdv faces the eye (-z), negated when flip_normal will negate it again.
  const float sv = flip_normal ? 2.0f : -2.0f;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const int v = j * w + i;
      const size_t k = item_of(k0, i);
      if (k >= n) {  // a grid laid out for more points than the range has
        out.P[v] = out.dPdu[v] = out.dPdv[v] = Vec3(NAN);
        continue;
      }
      const float rad = radius_[k];
      Vec3 a, b;
      axes(k, a, b);
      if (a == Vec3(0.0f)) {
        out.dPdu[v] = Vec3(2.0f * rad, 0.0f, 0.0f);
        out.dPdv[v] = Vec3(0.0f, sv * rad, 0.0f);
      } else {  // dPdu x dPdv along N, negated when flip_normal will negate it again
        out.dPdu[v] = 2.0f * a;
        out.dPdv[v] = (flip_normal ? -2.0f : 2.0f) * b;
      }
      out.P[v] =
          P_[k] + (float(i % 2) - 0.5f) * out.dPdu[v] + (float(j) / float(nv) - 0.5f) * out.dPdv[v];
    }
}

bool PointsShape::keeps_point(double u, double v) const {
  const double x = u - 0.5, y = v - 0.5;
  return x * x + y * y <= 0.25;
}

bool PointsShape::own_var(size_t index, const ParamRange& r, int nu, int nv, float* out) const {
  const ShapeVar& var = vars[index];
  if (var.interp == VarInterp::Constant) return false;
  const size_t n = P_.size(), k0 = first(r), c = var.components;
  const int w = nu + 1;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const size_t k = std::min(n - 1, item_of(k0, i));
      std::copy_n(var.data.begin() + k * c, c, out + (static_cast<size_t>(j) * w + i) * c);
    }
  return true;
}

std::shared_ptr<PointsShape> build_points(const ParamList& params, const Mat4& camera_from_object,
                                          bool reorder, const SourceLoc& loc,
                                          const std::string& request) {
  const std::vector<DVec3> P = collect_positions(params, Mat4(1.0), loc, request);
  if (P.size() > std::numeric_limits<uint32_t>::max())
    throw SceneError(loc, request, "more than 2^32 - 1 points");
  ClassCounts counts;  // every class but constant is one item per point
  counts.uniform = counts.varying = counts.vertex = counts.facevarying = P.size();
  const std::vector<PrimVarInput> inputs =
      collect_primvars(params, counts, camera_from_object, loc, request);
  if (P.empty()) return nullptr;
  std::vector<uint32_t> order(P.size());
  std::iota(order.begin(), order.end(), 0u);
  if (reorder) order = batch_split_order(P);
  // Widths are object-space lengths; a transform that scales unevenly scales them by its mean.
  const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(camera_from_object))));
  std::vector<float> radius = point_radii(inputs, order, scale, loc, request);
  std::vector<Vec3> centres(P.size());
  for (size_t k = 0; k < P.size(); ++k)
    centres[k] = Vec3(transform_point(camera_from_object, P[order[k]]));
  auto shape = std::make_shared<PointsShape>(std::move(centres), std::move(radius),
                                             disk_normals(inputs, order));
  auto items = std::make_shared<BatchItems>(P.size(), 1);
  for (const PrimVarInput& in : inputs)
    if (in.name != "width" && in.name != "constantwidth")
      shape->vars.push_back(point_var(in, order, items));
  return shape;
}

}  // namespace reyes
