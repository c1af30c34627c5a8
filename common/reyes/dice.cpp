#include "common/reyes/dice.h"

#include <array>

#include "common/reyes/stitch.h"

namespace reyes {

namespace {

// Fills zero-length normals (poles, collapsed edges) from a neighbour along v, then u.
void repair_normals(Grid& g) {
  const int w = g.nu + 1, h = g.nv + 1;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      Vec3& n = g.Ng[j * w + i];
      if (glm::dot(n, n) > 0.0f) continue;
      for (int r = 1; r < std::max(w, h) && glm::dot(n, n) == 0.0f; ++r) {
        const int cand[4][2] = {{i, j - r}, {i, j + r}, {i - r, j}, {i + r, j}};
        for (const auto& c : cand) {
          if (c[0] < 0 || c[1] < 0 || c[0] >= w || c[1] >= h) continue;
          const Vec3& m = g.Ng[c[1] * w + c[0]];
          if (glm::dot(m, m) > 0.0f) {
            n = m;
            break;
          }
        }
      }
    }
}

}  // namespace

void dice_motion_keys(const Piece& piece, int nu, int nv, const Camera& camera, Grid& g) {
  const ScenePrimitive& prim = *piece.prim;
  g.raster_keys.assign(prim.keys.size(), {});
  g.raster_keys[0] = g.raster;
  g.key_times = prim.times;
  SurfaceSamples s;
  for (size_t k = 1; k < prim.keys.size(); ++k) {
    prim.keys[k]->eval(piece.range, nu, nv, s);
    stitch_positions(piece, *prim.keys[k], nu, nv, s.P);
    auto& out = g.raster_keys[k];
    out.resize(s.P.size());
    for (size_t i = 0; i < s.P.size(); ++i)
      out[i] = (camera.perspective() && !(s.P[i].z > 0.0f))
                   ? Vec3(NAN)
                   : Vec3(camera.raster_from_camera(DVec3(s.P[i])));
  }
}

namespace {

// s = u and t = v, or for a parametric surface under TextureCoordinates the bilinear blend
// of its four corners' (s, t) at (u, v).
void default_st(const Shape& shape, const Attributes& attrs, Grid& g) {
  g.s = g.u;
  g.t = g.v;
  static constexpr std::array<float, 8> kIdentity{0, 0, 1, 0, 0, 1, 1, 1};
  if (!shape.parametric || attrs.st_corners == kIdentity) return;
  const auto& c = attrs.st_corners;
  for (size_t k = 0; k < g.u.size(); ++k) {
    const float u = g.u[k], v = g.v[k];
    const float w00 = (1 - u) * (1 - v), w10 = u * (1 - v), w01 = (1 - u) * v, w11 = u * v;
    g.s[k] = w00 * c[0] + w10 * c[2] + w01 * c[4] + w11 * c[6];
    g.t[k] = w00 * c[1] + w10 * c[3] + w01 * c[5] + w11 * c[7];
  }
}

}  // namespace

void dice(const Piece& piece, int nu, int nv, Grid& g) {
  dice_uniform(piece, nu, nv, g);
  stitch_grid(piece, g);
}

void dice_uniform(const Piece& piece, int nu, int nv, Grid& g) {
  dice_vertices(piece, nu, nv, g);
  if (!piece.prim->shape->keep_mask(piece.range, nu, nv, g.keep)) g.keep.clear();
}

void dice_vertices(const Piece& piece, int nu, int nv, Grid& g) {
  const Shape& shape = *piece.prim->shape;
  const Attributes& attrs = *piece.prim->attrs;
  g.nu = nu;
  g.nv = nv;
  const int n = g.size();
  SurfaceSamples s;
  shape.eval(piece.range, nu, nv, s);
  g.P = std::move(s.P);
  g.dPdu = std::move(s.dPdu);
  g.dPdv = std::move(s.dPdv);
  g.Ng.resize(n);
  const float sign = shape.flip_normal ? -1.0f : 1.0f;
  for (int k = 0; k < n; ++k) {
    Vec3 c = glm::cross(g.dPdu[k], g.dPdv[k]) * sign;
    float l = glm::length(c);
    g.Ng[k] = (l > 0.0f && std::isfinite(l)) ? c / l : Vec3(0.0f);
  }
  repair_normals(g);
  g.N = g.Ng;
  g.keep.clear();

  // Shader-visible u, v: the piece's range mapped into the shape's window.
  const ParamRange& w = shape.uv_window;
  g.u.resize(n);
  g.v.resize(n);
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      int k = j * (nu + 1) + i;
      g.u[k] = static_cast<float>(w.u0 + (w.u1 - w.u0) * piece.range.u_at(i, nu));
      g.v[k] = static_cast<float>(w.v0 + (w.v1 - w.v0) * piece.range.v_at(j, nv));
    }
  g.du = static_cast<float>((w.u1 - w.u0) * (piece.range.u1 - piece.range.u0) / nu);
  g.dv = static_cast<float>((w.v1 - w.v0) * (piece.range.v1 - piece.range.v0) / nv);
  shape.own_uv(piece.range, nu, nv, g.u, g.v, g.du, g.dv);  // a batch of items: theirs instead
  default_st(shape, attrs, g);
  g.Cs.set_uniform(attrs.color);
  g.Os.set_uniform(attrs.opacity);
  g.user.clear();

  std::vector<float> buf;
  for (size_t vi = 0; vi < shape.vars.size(); ++vi) {
    const ShapeVar& var = shape.vars[vi];
    buf.resize(static_cast<size_t>(n) * var.components);
    if (!shape.own_var(vi, piece.range, nu, nv, buf.data()))
      eval_shape_var(var, piece.range, nu, nv, buf.data());
    auto as_vec3 = [&](std::vector<Vec3>& dst) {
      dst.resize(n);
      for (int k = 0; k < n; ++k) dst[k] = Vec3(buf[k * 3], buf[k * 3 + 1], buf[k * 3 + 2]);
    };
    if (var.name == "N" && var.components == 3) {
      as_vec3(g.N);
    } else if (var.name == "Cs" && var.components == 3) {
      g.Cs.resize_varying(n);
      as_vec3(g.Cs.data);
    } else if (var.name == "Os" && var.components == 3) {
      g.Os.resize_varying(n);
      as_vec3(g.Os.data);
    } else if (var.name == "s" && var.components == 1) {
      g.s.assign(buf.begin(), buf.end());
    } else if (var.name == "t" && var.components == 1) {
      g.t.assign(buf.begin(), buf.end());
    } else if (var.name == "st" && var.components == 2) {
      for (int k = 0; k < n; ++k) {
        g.s[k] = buf[k * 2];
        g.t[k] = buf[k * 2 + 1];
      }
    } else {
      GridUserVar uv;
      uv.name = var.name;
      uv.components = var.components;
      uv.uniform = var.interp == VarInterp::Constant;
      uv.data = uv.uniform ? std::vector<float>(buf.begin(), buf.begin() + var.components) : buf;
      g.user.push_back(std::move(uv));
    }
  }
}

}  // namespace reyes
