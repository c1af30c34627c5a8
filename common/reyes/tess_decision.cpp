#include "common/reyes/tess_decision.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace reyes {

namespace {

// Raster-space lengths of the piece along u and along v, from a coarse test grid:
// the longest row (u) and the longest column (v).
void raster_lengths(const Piece& piece, const Camera& camera, double& lu, double& lv) {
  constexpr int n = 4;
  SurfaceSamples s;
  piece.prim->shape->eval(piece.range, n, n, s);
  DVec3 r[(n + 1) * (n + 1)];
  for (int k = 0; k < (n + 1) * (n + 1); ++k) r[k] = camera.raster_from_camera(DVec3(s.P[k]));
  lu = lv = 0.0;
  for (int j = 0; j <= n; ++j) {
    double row = 0, col = 0;
    for (int i = 0; i < n; ++i) {
      row += glm::length(glm::dvec2(r[j * (n + 1) + i + 1]) - glm::dvec2(r[j * (n + 1) + i]));
      col += glm::length(glm::dvec2(r[(i + 1) * (n + 1) + j]) - glm::dvec2(r[i * (n + 1) + j]));
    }
    lu = std::max(lu, row);
    lv = std::max(lv, col);
  }
  if (!std::isfinite(lu)) lu = 1e30;
  if (!std::isfinite(lv)) lv = 1e30;
}

// GeometricApproximation "motionfactor" and "focusfactor": a piece blurred over many pixels
// is shaded coarser, by factor * (blur in pixels) / 16, never finer than its ShadingRate.
// `r` is sampled at nu x nv intervals for the motion; zlo..zhi are its depths.
double blur_rate_scale(const ScenePrimitive& prim, const ParamRange& r, int nu, int nv, double zlo,
                       double zhi, const Camera& camera) {
  const Attributes& a = *prim.attrs;
  double scale = 1.0;
  if (a.motion_factor > 0 && prim.moves()) {
    SurfaceSamples s0, s1;
    prim.keys.front()->eval(r, nu, nv, s0);
    prim.keys.back()->eval(r, nu, nv, s1);
    double moved = 0;
    for (size_t i = 0; i < s0.P.size(); ++i)
      moved = std::max(moved, glm::length(glm::dvec2(camera.raster_from_camera(DVec3(s1.P[i]))) -
                                          glm::dvec2(camera.raster_from_camera(DVec3(s0.P[i])))));
    if (std::isfinite(moved)) scale = std::max(scale, a.motion_factor * moved / 16.0);
  }
  if (a.focus_factor > 0 && camera.depth_of_field()) {
    double coc = 2.0 * std::min(camera.coc_radius(zlo), camera.coc_radius(zhi));
    if (std::isfinite(coc)) scale = std::max(scale, a.focus_factor * coc / 16.0);
  }
  return scale;
}

// The length of a micropolygon's side at the shading rate, scaled for blur.
double micropolygon_side(const ScenePrimitive& prim, double blur_scale) {
  return std::sqrt(std::max(1e-6, double(prim.attrs->shading_rate) * blur_scale));
}

// Vertex count of an edge, from the edge alone (its length on screen at the primitive's
// shading rate), so that the pieces on both sides of it count the same.
int edge_count(const ScenePrimitive& prim, int side, const EdgeRef& e, double fixed,
               const Camera& camera) {
  constexpr int n = 4;  // as raster_lengths measures a piece's rows and columns
  const ParamRange r = edge_range(e, side, fixed);
  const int nu = along_u(side) ? n : 0, nv = along_u(side) ? 0 : n;  // one row of points
  SurfaceSamples s;
  prim.shape->eval(r, nu, nv, s);
  double len = 0, zlo = 1e30, zhi = -1e30;
  DVec3 prev = camera.raster_from_camera(DVec3(s.P[0]));
  for (int k = 0; k <= n; ++k) {
    const DVec3 q = camera.raster_from_camera(DVec3(s.P[k]));
    if (k > 0) len += glm::length(glm::dvec2(q) - glm::dvec2(prev));
    prev = q;
    zlo = std::min(zlo, double(s.P[k].z));
    zhi = std::max(zhi, double(s.P[k].z));
  }
  const double side_len =
      micropolygon_side(prim, blur_rate_scale(prim, r, nu, nv, zlo, zhi, camera));
  constexpr double kMost = 1 << 24;
  const double t = len / side_len;
  return static_cast<int>(std::isfinite(t) ? std::clamp(std::ceil(t), 1.0, kMost) : kMost);
}

// Decides the vertex count of every edge of `p` not yet counted.
PieceEdges counted_edges(const Piece& p, const Camera& camera) {
  PieceEdges e = p.edges;
  for (int side = 0; side < 4; ++side) {
    if (e[side].T > 0) continue;
    double c, d, fixed;
    side_interval(p.range, side, c, d, fixed);
    e[side].T = edge_count(*p.prim, side, e[side], fixed, camera);
  }
  return e;
}

// The fewest micropolygons along each side of `p`: its edges' points there.
std::array<int, 4> side_intervals(const Piece& p, const PieceEdges& e) {
  std::array<int, 4> n{};
  for (int side = 0; side < 4; ++side) {
    double c, d, fixed;
    side_interval(p.range, side, c, d, fixed);
    n[side] = edge_intervals(e[side], c, d);
  }
  return n;
}

// A side whose edge needs more vertices than a grid holds: the piece is split across it, at
// its middle, as the piece on the other side is.
std::optional<TessAction> forced_split(const PieceEdges& e, int cap) {
  int worst = cap, side = -1;
  for (int k = 0; k < 4; ++k)
    if (e[k].T > worst) worst = e[k].T, side = k;
  if (side < 0) return std::nullopt;
  return along_u(side) ? TessAction::SplitU : TessAction::SplitV;
}

double middle(const Piece& p, TessAction a) {
  return a == TessAction::SplitU ? 0.5 * (p.range.u0 + p.range.u1)
                                 : 0.5 * (p.range.v0 + p.range.v1);
}

TessAction split_longer(const Piece& p, double lu, double lv) {
  if (lu == lv)
    return (p.range.u1 - p.range.u0) >= (p.range.v1 - p.range.v0) ? TessAction::SplitU
                                                                  : TessAction::SplitV;
  return lu > lv ? TessAction::SplitU : TessAction::SplitV;
}

// The halves of `p` split across u (or v).
std::pair<Piece, Piece> halves(const Piece& p, bool along_u) {
  Piece a = p, b = p;
  const double mid = middle(p, along_u ? TessAction::SplitU : TessAction::SplitV);
  (along_u ? a.range.u1 : a.range.v1) = mid;
  (along_u ? b.range.u0 : b.range.v0) = mid;
  return {a, b};
}

// Where a piece is split: at the lattice point nearest the middle of the cut side with more
// points, so that side's halves end where its vertices are (a split between lattice points
// moves the corners there to the nearer one, which distorts the micropolygons beside them).
double split_point(const Piece& p, const PieceEdges& e, TessAction a) {
  const bool u = a == TessAction::SplitU;
  const int s0 = u ? kSideV0 : kSideU0, s1 = u ? kSideV1 : kSideU1;
  const double c = u ? p.range.u0 : p.range.v0, d = u ? p.range.u1 : p.range.v1;
  const EdgeRef& edge = edge_intervals(e[s0], c, d) >= edge_intervals(e[s1], c, d) ? e[s0] : e[s1];
  const double mid = 0.5 * (c + d);
  if (edge.T <= 0) return mid;
  const double t = (mid - edge.a) / (edge.b - edge.a) * edge.T;
  const double at = lattice_param(edge, static_cast<int>(std::round(t)));
  const double margin = 1e-6 * (d - c);  // strictly inside, or the middle after all
  return at > c + margin && at < d - margin ? at : mid;
}

// Halves of a split that no longer straddle the eye plane inside the view: in front of the
// near plane, behind it, or outside the frustum of the whole image.
int settled_halves(const Piece& p, bool along_u, const Camera& camera) {
  const auto [a, b] = halves(p, along_u);
  int n = 0;
  for (const Piece* h : {&a, &b}) {
    const Box3 box = piece_bound(*h);
    n += box.lo.z >= camera.near_clip() || box.hi.z < camera.near_clip() ||
         camera.outside_frustum(box, camera.image_rect());
  }
  return n;
}

// How a piece that straddles the eye plane is split: the way that settles more halves, the
// direction that moves most in depth first (a ground plane under the camera: one half falls
// in front of the eye). When neither settles any, the directions alternate, so a band of a
// sphere around the camera along the eye plane (thin in depth, wide) is cut sideways too
// until the frustum's sides cull its pieces, instead of being split to "eyesplits".
TessAction eye_split_direction(const Piece& piece, const Camera& camera) {
  SurfaceSamples s;
  piece.prim->shape->eval(piece.range, 2, 2, s);
  const double dzu = std::abs(s.P[2].z - s.P[0].z) + std::abs(s.P[8].z - s.P[6].z);
  const double dzv = std::abs(s.P[6].z - s.P[0].z) + std::abs(s.P[8].z - s.P[2].z);
  const bool deep_u = dzu >= dzv;
  const int first = settled_halves(piece, deep_u, camera),
            second = settled_halves(piece, !deep_u, camera);
  bool along_u = deep_u;
  if (second > first)
    along_u = !deep_u;
  else if (first == 0 && second == 0 && piece.eye_splits % 2 == 1)
    along_u = !deep_u;
  return along_u ? TessAction::SplitU : TessAction::SplitV;
}

// A shape that dices itself (Shape::own_dice, Points) is diced whole when its grid fits,
// else split along u. One that straddles the eye plane is split too, so that each piece ends
// in front (culled by its raster bound in other buckets), behind (culled), or as one item:
// the hider drops samples before the near plane and vertices behind the eye, so such a piece
// needs no eye splits, and dicing it whole would put it in every bucket.
TessDecision own_dice_decision(const Piece& piece, const Box3& b, const Camera& camera,
                               const Limits& limits, int nu, int nv) {
  TessDecision d;
  const bool straddles = camera.perspective() && b.lo.z < camera.near_clip();
  const bool can_split = nu > 1 && piece.depth < limits.max_split_depth;
  if (can_split && (straddles || double(nu) * nv > limits.gridsize)) {
    d.action = TessAction::SplitU;
    d.split_at = middle(piece, d.action);
    return d;
  }
  d.action = TessAction::Dice;
  d.nu = nu;
  d.nv = nv;
  return d;
}

}  // namespace

TessDecision decide(const Piece& piece, const Box3& b, const Camera& camera, const Limits& limits) {
  TessDecision d;
  d.edges = piece.edges;
  if (b.empty() || !b.finite()) return d;  // NaN or Inf positions: nothing to render
  if (b.hi.z < camera.near_clip() || b.lo.z > camera.far_clip()) return d;
  int own_nu = 0, own_nv = 0;
  if (piece.prim->shape->own_dice(piece.range, own_nu, own_nv))
    return own_dice_decision(piece, b, camera, limits, own_nu, own_nv);
  if (camera.perspective() && b.lo.z < camera.near_clip()) {
    // Straddles the near plane: points at or behind the eye cannot be projected.
    if (piece.eye_splits >= limits.eyesplits || piece.depth >= limits.max_split_depth) {
      d.eye_culled = true;
      return d;
    }
    d.action = eye_split_direction(piece, camera);
    d.split_at = middle(piece, d.action);
    d.eye_split = true;
    return d;
  }
  double lu, lv;
  raster_lengths(piece, camera, lu, lv);
  const double side = micropolygon_side(
      *piece.prim, blur_rate_scale(*piece.prim, piece.range, 2, 2, b.lo.z, b.hi.z, camera));
  const double m = piece.prim->shape->min_dice();
  d.edges = counted_edges(piece, camera);
  const std::array<int, 4> sides = side_intervals(piece, d.edges);
  const double nu =
      std::max({1.0, std::ceil(lu / side), std::ceil(m * (piece.range.u1 - piece.range.u0) - 1e-9),
                double(sides[kSideV0]), double(sides[kSideV1])});
  const double nv =
      std::max({1.0, std::ceil(lv / side), std::ceil(m * (piece.range.v1 - piece.range.v0) - 1e-9),
                double(sides[kSideU0]), double(sides[kSideU1])});
  const double cap = limits.gridsize;
  const std::optional<TessAction> forced = forced_split(d.edges, limits.gridsize);
  if (!forced && nu * nv <= cap) {
    d.action = TessAction::Dice;
    d.nu = static_cast<int>(nu);
    d.nv = static_cast<int>(nv);
    return d;
  }
  if (piece.depth >= limits.max_split_depth) {
    // Too deep to split further: dice as finely as the grid size allows.
    double scale = std::min(1.0, std::sqrt(cap / (nu * nv)));
    d.action = TessAction::Dice;
    d.nu = static_cast<int>(std::clamp(std::floor(nu * scale), 1.0, cap));
    d.nv = static_cast<int>(std::clamp(std::floor(cap / d.nu), 1.0, cap));
    d.depth_clamped = true;
    return d;
  }
  if (forced)
    d.action = *forced;
  else if (nu != nv)
    d.action = nu > nv ? TessAction::SplitU : TessAction::SplitV;
  else
    d.action = split_longer(piece, lu, lv);
  d.split_at = forced ? middle(piece, d.action) : split_point(piece, d.edges, d.action);
  return d;
}

}  // namespace reyes
