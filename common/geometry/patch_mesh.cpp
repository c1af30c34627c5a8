#include "common/geometry/patch_mesh.h"

#include "common/geometry/bicubic_patch.h"
#include "common/geometry/bilinear_patch.h"
#include "common/geometry/primvars.h"

namespace reyes {

namespace {

using M4 = std::array<double, 16>;

constexpr M4 kBezier = {-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0};
// Inverse of the Bezier basis: power coefficients -> Bezier control points.
constexpr M4 kBezierInverse = {0, 0, 0, 1, 0, 0, 1.0 / 3, 1, 0, 1.0 / 3, 2.0 / 3, 1, 1, 1, 1, 1};

M4 mul(const M4& a, const M4& b) {
  M4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i * 4 + j] += a[i * 4 + k] * b[k * 4 + j];
  return r;
}

// Applies the change of basis to a 4x4 array of control values: Gb = Mv * G * Mu^T.
template <class T>
std::array<T, 16> to_bezier(const std::array<T, 16>& g, const M4& mu, const M4& mv) {
  std::array<T, 16> tmp{}, out{};
  for (int a = 0; a < 4; ++a)
    for (int j = 0; j < 4; ++j) {
      T s{};
      for (int b = 0; b < 4; ++b) s = s + g[a * 4 + b] * mu[j * 4 + b];
      tmp[a * 4 + j] = s;
    }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      T s{};
      for (int a = 0; a < 4; ++a) s = s + tmp[a * 4 + j] * mv[i * 4 + a];
      out[i * 4 + j] = s;
    }
  return out;
}

int patches_along(bool bicubic, int n, bool periodic, int step) {
  if (!bicubic) return periodic ? n : n - 1;
  return periodic ? n / step : (n - 4) / step + 1;
}

}  // namespace

std::optional<Basis> standard_basis(const std::string& name) {
  Basis b;
  if (name == "bezier") {
    b.m = kBezier;
    b.step = 3;
  } else if (name == "b-spline" || name == "bspline") {
    b.m = {-1, 3, -3, 1, 3, -6, 3, 0, -3, 0, 3, 0, 1, 4, 1, 0};
    for (double& x : b.m) x /= 6.0;
    b.step = 1;
  } else if (name == "catmull-rom" || name == "catmullrom") {
    b.m = {-1, 3, -3, 1, 2, -5, 4, -1, -1, 0, 1, 0, 0, 2, 0, 0};
    for (double& x : b.m) x /= 2.0;
    b.step = 1;
  } else if (name == "hermite") {
    b.m = {2, 1, -2, 1, -3, -2, 3, -1, 0, 1, 0, 0, 1, 0, 0, 0};
    b.step = 2;
  } else if (name == "power") {
    b.m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    b.step = 4;
  } else {
    return std::nullopt;
  }
  return b;
}

std::vector<std::shared_ptr<Shape>> build_patch_mesh(const PatchMeshSpec& s,
                                                     const ParamList& params,
                                                     const Mat4& camera_from_object,
                                                     bool flip_normal, const SourceLoc& loc,
                                                     const std::string& request) {
  const int ustep = s.bicubic ? s.ubasis.step : 1, vstep = s.bicubic ? s.vbasis.step : 1;
  if (ustep < 1 || vstep < 1) throw SceneError(loc, request, "basis step must be at least 1");
  auto check_dim = [&](int n, bool periodic, int step, const char* axis) {
    int minimum = s.bicubic ? 4 : 2;
    bool ok = periodic ? (n >= (s.bicubic ? step : 1) && n % step == 0)
                       : (n >= minimum && (n - minimum) % (s.bicubic ? step : 1) == 0);
    if (!ok)
      throw SceneError(loc, request,
                       std::string("n") + axis + " = " + std::to_string(n) + " does not fit a " +
                           (periodic ? "periodic" : "nonperiodic") + " mesh with step " +
                           std::to_string(step));
  };
  check_dim(s.nu, s.uperiodic, ustep, "u");
  check_dim(s.nv, s.vperiodic, vstep, "v");
  std::vector<DVec3> P = collect_positions(params, camera_from_object, loc, request);
  const size_t nvert = static_cast<size_t>(s.nu) * s.nv;
  if (P.size() != nvert)
    throw SceneError(loc, request,
                     "has " + std::to_string(P.size()) + " points; " + std::to_string(s.nu) +
                         " x " + std::to_string(s.nv) + " = " + std::to_string(nvert) + " needed");
  const int nup = patches_along(s.bicubic, s.nu, s.uperiodic, ustep);
  const int nvp = patches_along(s.bicubic, s.nv, s.vperiodic, vstep);
  const int nuv = s.uperiodic ? nup : nup + 1, nvv = s.vperiodic ? nvp : nvp + 1;
  ClassCounts counts;
  counts.uniform = static_cast<size_t>(nup) * nvp;
  counts.varying = counts.facevarying = static_cast<size_t>(nuv) * nvv;
  counts.vertex = nvert;
  if (!s.bicubic) counts.varying = counts.facevarying = nvert;
  std::vector<PrimVarInput> inputs =
      collect_primvars(params, counts, camera_from_object, loc, request);

  const M4 mu = mul(kBezierInverse, s.ubasis.m), mv = mul(kBezierInverse, s.vbasis.m);
  std::vector<std::shared_ptr<Shape>> shapes;
  for (int pv = 0; pv < nvp; ++pv)
    for (int pu = 0; pu < nup; ++pu) {
      std::shared_ptr<Shape> shape;
      CornerIndices idx;
      idx.uniform = static_cast<size_t>(pv) * nup + pu;
      auto cp_index = [&](int a, int b) {  // a along v, b along u
        int row = (pv * vstep + a) % s.nv, col = (pu * ustep + b) % s.nu;
        return static_cast<size_t>(row) * s.nu + col;
      };
      if (s.bicubic) {
        std::array<DVec3, 16> g;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) g[a * 4 + b] = P[cp_index(a, b)];
        shape = std::make_shared<BicubicPatch>(to_bezier(g, mu, mv));
        for (int k = 0; k < 4; ++k) {
          int du = k & 1, dv = k >> 1;
          idx.varying[k] = idx.facevarying[k] =
              static_cast<size_t>((pv + dv) % nvv) * nuv + (pu + du) % nuv;
        }
      } else {
        std::array<size_t, 4> c = {cp_index(0, 0), cp_index(0, 1), cp_index(1, 0), cp_index(1, 1)};
        shape = std::make_shared<BilinearPatch>(
            std::array<DVec3, 4>{P[c[0]], P[c[1]], P[c[2]], P[c[3]]});
        idx.varying = idx.facevarying = idx.vertex = c;
      }
      for (const PrimVarInput& in : inputs) {
        if (s.bicubic && in.decl.cls == StorageClass::Vertex) {
          ShapeVar v;
          v.name = in.name;
          v.type = in.decl.type;
          v.components = in.components;
          v.interp = VarInterp::Bicubic;
          v.data.resize(16 * in.components);
          for (int m = 0; m < in.components; ++m) {
            std::array<double, 16> g;
            for (int a = 0; a < 4; ++a)
              for (int b = 0; b < 4; ++b)
                g[a * 4 + b] = in.data[cp_index(a, b) * in.components + m];
            auto bz = to_bezier(g, mu, mv);
            for (int q = 0; q < 16; ++q) v.data[q * in.components + m] = static_cast<float>(bz[q]);
          }
          shape->vars.push_back(std::move(v));
        } else {
          shape->vars.push_back(pick_var(in, idx));
        }
      }
      shape->flip_normal = flip_normal;
      shape->uv_window = {double(pu) / nup, double(pu + 1) / nup, double(pv) / nvp,
                          double(pv + 1) / nvp};
      shapes.push_back(std::move(shape));
    }
  return shapes;
}

}  // namespace reyes
