#include "common/reyes/sample_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/diagnostics.h"
#include "common/core/math.h"
#include "common/core/sample_hash.h"
#include "common/reyes/raster_triangle.h"
#include "common/reyes/sample_jitter.h"
#include "common/reyes/solid_filter.h"

namespace reyes {

using namespace raster;  // the triangle rasterizer's helpers (raster_triangle.h)

void sample_positions(const SampleLayout& L, bool jitter, uint32_t seed, std::vector<float>& x,
                      std::vector<float>& y) {
  x.resize(L.count());
  y.resize(L.count());
  const int S = L.per_pixel();
  std::vector<float> col(S + 16, 0.0f), row(S + 16, 0.0f);  // read a vector at a time
  for (int k = 0; k < S; ++k) col[k] = float(k % L.xs), row[k] = float(k / L.xs);
  for (int py = L.region.y0; py < L.region.y1; ++py)
    for (int px = L.region.x0; px < L.region.x1; ++px) {
      const size_t base = L.pixel_base(px, py);
      pixel_sample_positions(seed, px, py, L.xs, L.ys, S, jitter, col.data(), row.data(), &x[base],
                             &y[base]);
    }
}

namespace {

// A permutation of 0..n-1 from (seed, pixel, dimension): Fisher-Yates with hashed choices.
void permutation(uint32_t seed, int px, int py, uint32_t dim, int n, int* out) {
  for (int i = 0; i < n; ++i) out[i] = i;
  for (int i = n - 1; i > 0; --i) {
    uint32_t h = sample_hash(seed, px, py, static_cast<uint32_t>(i), dim);
    int j = static_cast<int>(h % static_cast<uint32_t>(i + 1));
    std::swap(out[i], out[j]);
  }
}

// Shirley-Chiu concentric map of the unit square onto the unit disk (keeps strata compact).
void concentric_disk(float a, float b, float& x, float& y) {
  float u = 2.0f * a - 1.0f, v = 2.0f * b - 1.0f;
  if (u == 0.0f && v == 0.0f) {
    x = y = 0.0f;
    return;
  }
  constexpr float kQuarterPi = 0.78539816339744830962f;
  float r, phi;
  if (std::abs(u) > std::abs(v)) {
    r = u;
    phi = kQuarterPi * (v / u);
  } else {
    r = v;
    phi = 2.0f * kQuarterPi - kQuarterPi * (u / v);
  }
  x = r * std::cos(phi);
  y = r * std::sin(phi);
}

}  // namespace

void sample_times(const SampleLayout& L, uint32_t seed, double open, double close,
                  std::vector<float>& t, std::vector<uint16_t>& by_stratum) {
  t.resize(L.count());
  by_stratum.resize(L.count());
  const int S = L.per_pixel();
  std::vector<int> perm(S);
  for (int py = L.region.y0; py < L.region.y1; ++py)
    for (int px = L.region.x0; px < L.region.x1; ++px) {
      permutation(seed, px, py, 10, S, perm.data());
      size_t base = L.pixel_base(px, py);
      for (int k = 0; k < S; ++k) {
        float j = to_unit_float(sample_hash(seed, px, py, k, 2));
        t[base + k] = static_cast<float>(open + (close - open) * ((perm[k] + j) / S));
        by_stratum[base + perm[k]] = static_cast<uint16_t>(k);
      }
    }
}

void sample_lens(const SampleLayout& L, uint32_t seed, std::vector<float>& lu,
                 std::vector<float>& lv) {
  lu.resize(L.count());
  lv.resize(L.count());
  const int S = L.per_pixel();
  std::vector<int> perm(S);
  for (int py = L.region.y0; py < L.region.y1; ++py)
    for (int px = L.region.x0; px < L.region.x1; ++px) {
      permutation(seed, px, py, 11, S, perm.data());
      size_t base = L.pixel_base(px, py);
      for (int k = 0; k < S; ++k) {
        int cell = perm[k], cx = cell % L.xs, cy = cell / L.xs;
        float a = (cx + to_unit_float(sample_hash(seed, px, py, k, 3))) / L.xs;
        float b = (cy + to_unit_float(sample_hash(seed, px, py, k, 4))) / L.ys;
        concentric_disk(a, b, lu[base + k], lv[base + k]);
      }
    }
}

SampleBuffer::SampleBuffer(const SampleLayout& layout, bool jitter, uint32_t seed,
                           bool use_fragments, const Limits& limits, const SampleDims& dims)
    : layout_(layout), use_fragments_(use_fragments), limits_(limits) {
  const size_t n = layout.count();
  size_t bytes = n * (2 * sizeof(float) + sizeof(float) + 2 * sizeof(Color)) +
                 (use_fragments ? n * (sizeof(int32_t) + sizeof(uint16_t)) : 0);
  if (static_cast<long long>(bytes) > limits.max_bucket_bytes)
    throw LimitError("bucket needs " + std::to_string(bytes >> 20) +
                     " MiB of samples, over limit \"bucketmemory\" (" +
                     std::to_string(limits.max_bucket_bytes >> 20) +
                     " MiB); use smaller buckets or fewer PixelSamples");
  sample_positions(layout, jitter, seed, x_, y_);
  // Sample k of a pixel is in stratum column k % xs (sample_positions); -1 past the end, so
  // that a vector read there asks about no column.
  stratum_col_.assign(layout.per_pixel() + 64, -1.0f);
  for (int k = 0; k < layout.per_pixel(); ++k) stratum_col_[k] = static_cast<float>(k % layout.xs);
  if (dims.time) sample_times(layout, seed, dims.shutter_open, dims.shutter_close, t_, by_stratum_);
  shutter_open_ = dims.shutter_open;
  shutter_close_ = dims.shutter_close;
  if (dims.lens) sample_lens(layout, seed, lu_, lv_);
  depth_.assign(n, std::numeric_limits<float>::infinity());
  color_.assign(n, Color(0.0f));
  alpha_.assign(n, Color(0.0f));
  if (use_fragments) {
    head_.assign(n, -1);
    count_.assign(n, 0);
  }
}

void SampleBuffer::keep_aovs(int floats) {
  if (floats <= 0) return;
  const long long bytes = static_cast<long long>(depth_.size()) * floats * sizeof(float);
  if (bytes + static_cast<long long>(memory_bytes()) > limits_.max_bucket_bytes)
    throw LimitError("arbitrary output variables need " + std::to_string(bytes >> 20) +
                     " MiB of samples, over limit \"bucketmemory\" (" +
                     std::to_string(limits_.max_bucket_bytes >> 20) + " MiB); use smaller buckets");
  aov_floats_ = floats;
  aov_.assign(depth_.size() * floats, 0.0f);
  aov_sample_.assign(floats, 0.0f);
  frag_aov_.assign(pool_.size() * floats, 0.0f);
}

const float* SampleBuffer::aov_at(const Grid& g, int a, int b, int c, float l0, float l1, float l2,
                                  bool smooth, int flat) {
  if (aov_floats_ == 0 || g.aov.empty()) return nullptr;
  const size_t F = aov_floats_;
  const float *va = &g.aov[a * F], *vb = &g.aov[b * F], *vc = &g.aov[c * F];
  for (size_t k = 0; k < F; ++k)
    aov_sample_[k] = smooth ? l0 * va[k] + l1 * vb[k] + l2 * vc[k] : g.aov[flat * F + k];
  return aov_sample_.data();
}

void SampleBuffer::copy_aov(float* dst, const float* src, bool matte) const {
  if (matte || !src)
    std::fill_n(dst, aov_floats_, 0.0f);
  else
    std::copy_n(src, aov_floats_, dst);
}

bool SampleBuffer::hides(const Box3& b) const {
  if (!depth2_.empty() || solid_filter_) return false;
  const PixelRect& r = layout_.region;
  if (b.hi.x < r.x0 || b.hi.y < r.y0 || b.lo.x >= r.x1 || b.lo.y >= r.y1) return false;
  const int x0 = floor_clamped(b.lo.x, r.x0, r.x1 - 1), x1 = floor_clamped(b.hi.x, r.x0, r.x1 - 1);
  const int y0 = floor_clamped(b.lo.y, r.y0, r.y1 - 1), y1 = floor_clamped(b.hi.y, r.y0, r.y1 - 1);
  const float z = static_cast<float>(b.lo.z);
  if (!(z > -std::numeric_limits<float>::infinity())) return false;
  const int per = layout_.per_pixel();
  for (int py = y0; py <= y1; ++py) {
    const float* d = &depth_[layout_.pixel_base(x0, py)];
    for (int k = 0, n = (x1 - x0 + 1) * per; k < n; ++k)
      if (!(d[k] < z)) return false;
  }
  return true;
}

bool SampleBuffer::nearer_everywhere(const PixelRect& pixels, float zmin, float zmax) const {
  if (!depth2_.empty() || solid_filter_) return false;
  // A sample's depth is interpolated in float from the vertices' (its barycentrics come from
  // double edges): it lies within [zmin, zmax] up to a few ulps of the larger depth and of
  // the range, which this margin exceeds many times over.
  const float z = zmin - 1e-5f * (std::abs(zmin) + std::abs(zmax) + (zmax - zmin));
  if (!(z > -std::numeric_limits<float>::infinity())) return false;
  const int per = layout_.per_pixel();
  for (int py = pixels.y0; py <= pixels.y1; ++py) {
    const float* d = &depth_[layout_.pixel_base(pixels.x0, py)];
    for (int k = 0, n = (pixels.x1 - pixels.x0 + 1) * per; k < n; ++k)
      if (!(d[k] < z)) return false;
  }
  return true;
}

size_t SampleBuffer::memory_bytes() const {
  return x_.capacity() * 2 * sizeof(float) + depth_.capacity() * sizeof(float) +
         (aov_.capacity() + frag_aov_.capacity()) * sizeof(float) +
         (color_.capacity() + alpha_.capacity()) * sizeof(Color) + head_.capacity() * 4 +
         count_.capacity() * 2 + pool_.capacity() * sizeof(Fragment) +
         (claim_index_.capacity() + claim_first_.capacity()) * sizeof(uint32_t) +
         claim_values_.capacity() * sizeof(float);
}

void SampleBuffer::use_fragments() {
  if (use_fragments_) return;
  const size_t n = depth_.size();
  size_t surfaces = 0;
  for (size_t i = 0; i < n; ++i) surfaces += depth_[i] != std::numeric_limits<float>::infinity();
  const long long bytes = static_cast<long long>(n * (sizeof(int32_t) + sizeof(uint16_t)) +
                                                 surfaces * sizeof(Fragment));
  if (bytes > limits_.max_bucket_bytes)
    throw LimitError("transparent layers need more than limit \"bucketmemory\" (" +
                     std::to_string(limits_.max_bucket_bytes >> 20) + " MiB) in one bucket");
  use_fragments_ = true;
  head_.assign(n, -1);
  count_.assign(n, 0);
  pool_.reserve(surfaces);
  for (size_t i = 0; i < n; ++i) {
    if (depth_[i] == std::numeric_limits<float>::infinity()) continue;
    // The depth path keeps opaque surfaces only: alpha 1, or 0 for a matte one.
    const bool matte = alpha_[i] == Color(0.0f);
    pool_.push_back(Fragment{depth_[i], order_++, -1, matte, 0, color_[i], Color(1.0f)});
    head_[i] = static_cast<int32_t>(pool_.size() - 1);
    count_[i] = 1;
    if (aov_floats_ > 0) {
      const auto first = aov_.begin() + static_cast<std::ptrdiff_t>(i * aov_floats_);
      frag_aov_.insert(frag_aov_.end(), first, first + aov_floats_);
    }
  }
}

bool SampleBuffer::culled(size_t i, float z) {
  if (!(z >= depth_[i])) return false;  // (a NaN depth goes on, as it always has)
  ++stats_.sample_hits;
  if (z > depth_[i]) behind(i, z);
  if (use_fragments_) ++stats_.fragments_culled;
  return true;
}

// Inlined where the hider calls it (take_claims, insert_blurred), the depth path with it.
inline void SampleBuffer::write(size_t i, float z, const Color& C, const Color& O, bool matte,
                                const float* aov) {
  if (!culled(i, z)) write_unculled(i, z, C, O, matte, aov);
}

inline void SampleBuffer::write_unculled(size_t i, float z, const Color& C, const Color& O,
                                         bool matte, const float* aov) {
  ++stats_.sample_hits;
  if (use_fragments_) return write_fragment(i, z, C, O, matte, aov);
  if (z < depth_[i]) {  // strict: the first of equal depths wins, as in the A-buffer
    behind(i, depth_[i]);
    depth_[i] = z;
    color_[i] = matte ? Color(0.0f) : C;
    alpha_[i] = matte ? Color(0.0f) : Color(1.0f);
    if (aov_floats_ > 0) copy_aov(&aov_[i * aov_floats_], aov, matte);
  }
}

void SampleBuffer::write_fragment(size_t i, float z, const Color& C, const Color& O, bool matte,
                                  const float* aov) {
  if (count_[i] >= limits_.max_fragments_per_sample) {
    compact(i);
    if (z >= depth_[i]) {
      if (z > depth_[i]) behind(i, z);
      ++stats_.fragments_culled;
      return;
    }
    if (count_[i] >= limits_.max_fragments_per_sample)
      throw LimitError("a sample holds more than limit \"fragments\" (" +
                       std::to_string(limits_.max_fragments_per_sample) +
                       ") transparent layers that together stay below \"othreshold\" (" +
                       std::to_string(limits_.othreshold) +
                       "); raise Option \"limits\" \"fragments\"");
  }
  int32_t slot;
  if (free_ >= 0) {
    slot = free_;
    free_ = pool_[slot].next;
  } else {
    if (static_cast<long long>(pool_.size() + 1) * static_cast<long long>(sizeof(Fragment)) >
        limits_.max_bucket_bytes)
      throw LimitError("transparent layers need more than limit \"bucketmemory\" (" +
                       std::to_string(limits_.max_bucket_bytes >> 20) + " MiB) in one bucket");
    pool_.emplace_back();
    slot = static_cast<int32_t>(pool_.size() - 1);
    if (aov_floats_ > 0) frag_aov_.resize(pool_.size() * aov_floats_);
  }
  pool_[slot] = Fragment{z, order_++, head_[i], matte, solid_tag_, C, O};
  if (aov_floats_ > 0) copy_aov(&frag_aov_[static_cast<size_t>(slot) * aov_floats_], aov, matte);
  head_[i] = slot;
  ++count_[i];
  // An opaque fragment hides everything behind it from now on (a solid's only once its
  // solid's operations keep it, which only resolve() knows).
  if (!solid_ && std::min({O.r, O.g, O.b}) >= limits_.othreshold) depth_[i] = z;
}

void SampleBuffer::sorted_fragments(size_t i, std::vector<int32_t>& list) const {
  list.clear();
  for (int32_t f = head_[i]; f >= 0; f = pool_[f].next) list.push_back(f);
  std::sort(list.begin(), list.end(), [this](int32_t a, int32_t b) {
    const Fragment &fa = pool_[a], &fb = pool_[b];
    return fa.z < fb.z || (fa.z == fb.z && fa.order < fb.order);
  });
}

size_t SampleBuffer::composited_count(const std::vector<int32_t>& list, bool* opaque,
                                      bool through_solids) const {
  Color T(1.0f);
  for (size_t k = 0; k < list.size(); ++k) {
    if (through_solids && pool_[list[k]].solid) continue;  // may yet be dropped: hides nothing
    T *= Color(1.0f) - glm::clamp(pool_[list[k]].O, Color(0.0f), Color(1.0f));
    if (1.0f - std::max({T.r, T.g, T.b}) >= limits_.othreshold) {
      if (opaque) *opaque = true;
      return k + 1;
    }
  }
  return list.size();
}

void SampleBuffer::compact(size_t i) {
  // Composites front to back as resolve() does; the fragments behind the one that makes the
  // sample reach othreshold can never be seen (resolve stops there), so they are freed and
  // the cull depth moves to it. The result of resolve() is unchanged.
  std::vector<int32_t>& list = scratch_;
  sorted_fragments(i, list);
  bool opaque = false;
  const size_t keep = composited_count(list, &opaque, /*through_solids=*/true);
  if (opaque) depth_[i] = pool_[list[keep - 1]].z;
  if (keep == list.size()) return;
  for (size_t k = keep; k < list.size(); ++k) {
    pool_[list[k]].next = free_;
    free_ = list[k];
    ++stats_.fragments_culled;
  }
  // Relink the kept fragments (front first; resolve sorts again anyway).
  head_[i] = -1;
  for (size_t k = keep; k-- > 0;) {
    pool_[list[k]].next = head_[i];
    head_[i] = list[k];
  }
  count_[i] = static_cast<uint16_t>(keep);
}

bool SampleBuffer::facing(const Grid& g, int ia, int ib, int ic, int id, const InsertOptions& opt) {
  if (!opt.backface_cull && !solid_) return true;
  // Camera-space facing of the micropolygon from its diagonals, oriented like the grid's
  // normal.
  Vec3 n = glm::cross(g.P[id] - g.P[ia], g.P[ic] - g.P[ib]);
  if (glm::dot(n, g.Ng[ia]) < 0) n = -n;
  const Vec3 view = opt.perspective ? g.P[ia] : Vec3(0.0f, 0.0f, 1.0f);
  const bool front = glm::dot(n, view) <= 0;
  solid_tag_ = solid_ ? static_cast<uint16_t>(solid_ | (front ? SolidFilter::kFront : 0)) : 0;
  return front || !opt.backface_cull;
}

void SampleBuffer::insert(const Grid& g, const InsertOptions& opt) {
  solid_ = opt.solid_leaf;
  solid_tag_ = 0;
  const int w = g.nu + 1;
  const PixelRect& R = layout_.region;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const uint8_t keep = g.keep.empty() ? 1 : g.keep[j * g.nu + i];
      if (keep == 0) continue;  // trimmed away
      const int ia = j * w + i, ib = ia + 1, ic = ia + w, id = ic + 1;
      const Vec3 &a = g.raster[ia], &b = g.raster[ib], &c = g.raster[ic], &d = g.raster[id];
      if (!is_finite(a) || !is_finite(b) || !is_finite(c) || !is_finite(d)) continue;
      float zmin = std::min({a.z, b.z, c.z, d.z}), zmax = std::max({a.z, b.z, c.z, d.z});
      if (zmax < opt.near_clip || zmin > opt.far_clip) continue;
      float x0 = std::min({a.x, b.x, c.x, d.x}), x1 = std::max({a.x, b.x, c.x, d.x});
      float y0 = std::min({a.y, b.y, c.y, d.y}), y1 = std::max({a.y, b.y, c.y, d.y});
      if (x1 < R.x0 || y1 < R.y0 || x0 >= R.x1 || y0 >= R.y1) continue;
      if (!facing(g, ia, ib, ic, id, opt)) continue;
      ++stats_.micropolygons;
      const PixelRect pixels{floor_clamped(x0, R.x0, R.x1 - 1), floor_clamped(y0, R.y0, R.y1 - 1),
                             floor_clamped(x1, R.x0, R.x1 - 1), floor_clamped(y1, R.y0, R.y1 - 1)};
      if (opt.cull_hidden && nearer_everywhere(pixels, zmin, zmax)) {
        ++stats_.micropolygons_hidden;
        continue;
      }
      sample_quad(g, ia, ib, ic, id, keep, opt, pixels);
    }
}

namespace {

// What claim_values needs of triangle t of grid g (pointers into the grid).
TriangleValues triangle_values(const Grid& g, const RasterTriangle& t) {
  const int a = t.v[0], b = t.v[1], c = t.v[2];
  return {{t.E01.ax, t.E01.ay, t.E01.dx, t.E01.dy},
          {t.E12.ax, t.E12.ay, t.E12.dx, t.E12.dy},
          t.inv01,
          t.inv12,
          {&g.raster[a].x, &g.raster[b].x, &g.raster[c].x},
          {&g.Ci[a].r, &g.Ci[b].r, &g.Ci[c].r},
          {&g.Oi[a].r, &g.Oi[b].r, &g.Oi[c].r},
          g.Ci[a] == g.Ci[b] && g.Ci[b] == g.Ci[c],  // raster::blend's rule
          g.Oi[a] == g.Oi[b] && g.Oi[b] == g.Oi[c]};
}

}  // namespace

void SampleBuffer::take_claims(const Grid& g, const RasterTriangle& t1, const RasterTriangle* t2,
                               size_t found, int flat, uint8_t keep, const InsertOptions& opt) {
  const TriangleValues tv1 = triangle_values(g, t1), tv2 = t2 ? triangle_values(g, *t2) : tv1;
  const size_t stride = claim_index_.size();
  float* v = claim_values_.data();
  const ClaimValueArrays vals{v,
                              v + stride,
                              v + 2 * stride,
                              v + 3 * stride,
                              {v + 4 * stride, v + 5 * stride, v + 6 * stride},
                              {v + 7 * stride, v + 8 * stride, v + 9 * stride}};
  // The depth path keeps no opacity: with nothing else to ask, the nearest are written at once.
  const bool nearest =
      !use_fragments_ && aov_floats_ == 0 && depth2_.empty() && keep != 2 && opt.dissolve.whole();
  claim_values(tv1, tv2, x_.data(), y_.data(), {claim_index_.data(), claim_first_.data()}, found,
               opt.smooth && !(nearest && opt.matte), opt.smooth && !nearest, vals);
  if (nearest) return write_nearest(vals, found, opt, opt.smooth ? nullptr : &g.Ci[flat]);
  const int S = layout_.per_pixel();
  for (size_t h = 0; h < found; ++h) {
    const size_t si = claim_index_[h];
    const float z = vals.z[h];
    if (z < opt.near_clip || z > opt.far_clip) continue;
    const RasterTriangle& t = claim_first_[h] ? t1 : *t2;
    const int a = t.v[0], b = t.v[1], c = t.v[2];
    const float l0 = vals.l0[h], l1 = vals.l1[h], l2 = vals.l2[h];
    if (keep == 2 && !trim_keeps(g, opt.trim, a, b, c, l0, l1, l2)) continue;
    if (!opt.dissolve.whole()) {  // level-of-detail hook
      const int pixel = static_cast<int>(si / S), width = layout_.region.width();
      const int px = layout_.region.x0 + pixel % width, py = layout_.region.y0 + pixel / width;
      if (!opt.dissolve.keeps(px, py, static_cast<int>(si % S), S)) continue;
    }
    if (culled(si, z)) continue;  // hidden: its colours are not needed
    const float* aov = aov_at(g, a, b, c, l0, l1, l2, opt.smooth, flat);
    if (opt.smooth)
      write_unculled(si, z, Color(vals.C[0][h], vals.C[1][h], vals.C[2][h]),
                     Color(vals.O[0][h], vals.O[1][h], vals.O[2][h]), opt.matte, aov);
    else
      write_unculled(si, z, g.Ci[flat], g.Oi[flat], opt.matte, aov);
  }
}

void SampleBuffer::write_nearest(const ClaimValueArrays& vals, size_t found,
                                 const InsertOptions& opt, const Color* flat) {
  // What culled() and write_unculled() do on the depth path with nothing else kept: every
  // claim within the clipping range is a hit, and the nearest (strictly) is written.
  float* depth = depth_.data();
  Color *color = color_.data(), *alpha = alpha_.data();
  const Color opaque = opt.matte ? Color(0.0f) : Color(1.0f);
  uint64_t hits = 0;
  for (size_t h = 0; h < found; ++h) {
    const float z = vals.z[h];
    if (z < opt.near_clip || z > opt.far_clip) continue;
    ++hits;
    const size_t si = claim_index_[h];
    if (!(z < depth[si])) continue;
    depth[si] = z;
    color[si] = opt.matte ? Color(0.0f)
                : flat    ? *flat
                          : Color(vals.C[0][h], vals.C[1][h], vals.C[2][h]);
    alpha[si] = opaque;
  }
  stats_.sample_hits += hits;
}

void SampleBuffer::insert_blurred(const Grid& g, const InsertOptions& opt) {
  solid_ = opt.solid_leaf;
  solid_tag_ = 0;
  const int w = g.nu + 1;
  const PixelRect& R = layout_.region;
  const int S = layout_.per_pixel();
  const size_t K = std::max<size_t>(1, g.raster_keys.size());
  const bool moving = K > 1 && !t_.empty();
  const bool lens = opt.coc_x != 0.0f && !lu_.empty();
  auto key = [&](size_t k) -> const std::vector<Vec3>& {
    return K > 1 ? g.raster_keys[k] : g.raster;
  };
  // The time keys around t, and how far t lies between them.
  auto time_segment = [&](float t, size_t& seg, float& f) {
    seg = 0;
    while (seg + 2 < K && t > g.key_times[seg + 1]) ++seg;
    const float t0 = g.key_times[seg], t1 = g.key_times[seg + 1];
    f = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0f, 1.0f) : 0.0f;
  };
  // Where a vertex is at time t (linear between time keys) and through lens point (lu, lv).
  auto vertex_at = [&](int v, size_t seg, float f, float lu, float lv) {
    Vec3 p = moving ? key(seg)[v] + f * (key(seg + 1)[v] - key(seg)[v]) : g.raster[v];
    if (lens) {
      float c = opt.inv_focal_distance - 1.0f / p.z;
      p.x += opt.coc_x * lu * c;
      p.y += opt.coc_y * lv * c;
    }
    return p;
  };
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const uint8_t keep = g.keep.empty() ? 1 : g.keep[j * g.nu + i];
      if (keep == 0) continue;  // trimmed away
      const int idx[4] = {j * w + i, j * w + i + 1, (j + 1) * w + i, (j + 1) * w + i + 1};
      // Unblurred box over the motion, and the range of the lens factor (1/fd - 1/z).
      float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f, zmin = 1e30f, zmax = -1e30f;
      float kmin = 1e30f, kmax = -1e30f;
      bool finite = true;
      for (size_t k = 0; k < K; ++k)
        for (int v : idx) {
          const Vec3& p = key(k)[v];
          if (!is_finite(p)) finite = false;
          x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
          y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
          zmin = std::min(zmin, p.z), zmax = std::max(zmax, p.z);
          const float c = opt.inv_focal_distance - 1.0f / p.z;
          kmin = std::min(kmin, c), kmax = std::max(kmax, c);
        }
      if (!finite || zmax < opt.near_clip || zmin > opt.far_clip) continue;
      // The lens moves points by at most this much (the circle of confusion).
      const float kabs = lens ? std::max(std::abs(kmin), std::abs(kmax)) : 0.0f;
      const float pad_x = std::abs(opt.coc_x) * kabs + (lens ? 1e-3f : 0.0f);
      const float pad_y = std::abs(opt.coc_y) * kabs + (lens ? 1e-3f : 0.0f);
      const float ux0 = x0, ux1 = x1, uy0 = y0, uy1 = y1;
      x0 -= pad_x, x1 += pad_x, y0 -= pad_y, y1 += pad_y;
      if (x1 < R.x0 || y1 < R.y0 || x0 >= R.x1 || y0 >= R.y1) continue;
      if (!facing(g, idx[0], idx[1], idx[2], idx[3], opt)) continue;  // judged at shutter open
      ++stats_.micropolygons;
      // Slice the shutter so each slice only visits the pixels the micropolygon crosses
      // during it: the samples of time stratum m lie in [m, m+1) / S of the shutter.
      const float moved = std::max(ux1 - ux0, uy1 - uy0);
      const int slices = moving ? std::clamp(static_cast<int>(std::ceil(moved)), 1, S) : 1;
      for (int q = 0; q < slices; ++q) {
        const int m0 = q * S / slices, m1 = (q + 1) * S / slices;
        float sx0 = ux0, sx1 = ux1, sy0 = uy0, sy1 = uy1;  // unblurred box of this slice
        if (moving && slices > 1) {
          const double span = shutter_close_ - shutter_open_;
          const float ta = static_cast<float>(shutter_open_ + span * m0 / S);
          const float tb = static_cast<float>(shutter_open_ + span * m1 / S);
          sx0 = sy0 = 1e30f;
          sx1 = sy1 = -1e30f;
          auto add_time = [&](float t) {
            size_t seg;
            float f;
            time_segment(t, seg, f);
            for (int v : idx) {
              Vec3 p = key(seg)[v] + f * (key(seg + 1)[v] - key(seg)[v]);
              sx0 = std::min(sx0, p.x), sx1 = std::max(sx1, p.x);
              sy0 = std::min(sy0, p.y), sy1 = std::max(sy1, p.y);
            }
          };
          add_time(ta);
          add_time(tb);
          for (size_t k = 1; k + 1 < K; ++k)
            if (g.key_times[k] > ta && g.key_times[k] < tb) add_time(g.key_times[k]);
          // Float rounding of the time interpolation: keep a hair of margin.
          sx0 -= 1e-3f, sy0 -= 1e-3f, sx1 += 1e-3f, sy1 += 1e-3f;
        }
        // Clamped one past each end, so that a range outside the region stays empty.
        const int px0 = floor_clamped(sx0 - pad_x, R.x0, R.x1);
        const int px1 = floor_clamped(sx1 + pad_x, R.x0 - 1, R.x1 - 1);
        const int py0 = floor_clamped(sy0 - pad_y, R.y0, R.y1);
        const int py1 = floor_clamped(sy1 + pad_y, R.y0 - 1, R.y1 - 1);
        for (int py = py0; py <= py1; ++py)
          for (int px = px0; px <= px1; ++px) {
            const size_t base = layout_.pixel_base(px, py);
            for (int m = (moving ? m0 : 0); m < (moving ? m1 : S); ++m) {
              const size_t si = base + (moving ? by_stratum_[base + m] : m);
              // Level-of-detail hook: the dissolve value of the sample itself, not its stratum.
              if (!opt.dissolve.keeps(px, py, static_cast<int>(si - base), S)) continue;
              size_t seg = 0;
              float f = 0.0f;
              if (moving) time_segment(t_[si], seg, f);
              const float lu = lens ? lu_[si] : 0.0f, lv = lens ? lv_[si] : 0.0f;
              if (lens) {
                // Quick reject: where this lens position can move the slice's box.
                const float ax = opt.coc_x * lu, ay = opt.coc_y * lv;
                const float dx0 = std::min(ax * kmin, ax * kmax),
                            dx1 = std::max(ax * kmin, ax * kmax);
                const float dy0 = std::min(ay * kmin, ay * kmax),
                            dy1 = std::max(ay * kmin, ay * kmax);
                if (x_[si] < sx0 + dx0 - 1e-3f || x_[si] > sx1 + dx1 + 1e-3f ||
                    y_[si] < sy0 + dy0 - 1e-3f || y_[si] > sy1 + dy1 + 1e-3f)
                  continue;
              }
              Vec3 q[4];
              for (int c = 0; c < 4; ++c) q[c] = vertex_at(idx[c], seg, f, lu, lv);
              const int tris[2][3] = {{0, 1, 3}, {0, 3, 2}};
              for (const auto& t : tris) {
                float l0, l1, l2;
                if (!covers(q[t[0]], q[t[1]], q[t[2]], x_[si], y_[si], l0, l1, l2)) continue;
                const float z = l0 * q[t[0]].z + l1 * q[t[1]].z + l2 * q[t[2]].z;
                if (z < opt.near_clip || z > opt.far_clip) break;
                const int a = idx[t[0]], b = idx[t[1]], c = idx[t[2]];
                if (keep == 2 && !trim_keeps(g, opt.trim, a, b, c, l0, l1, l2)) break;
                const float* aov = aov_at(g, a, b, c, l0, l1, l2, opt.smooth, idx[0]);
                if (opt.smooth)
                  write(si, z, blend(g.Ci[a], g.Ci[b], g.Ci[c], l0, l1, l2),
                        blend(g.Oi[a], g.Oi[b], g.Oi[c], l0, l1, l2), opt.matte, aov);
                else
                  write(si, z, g.Ci[idx[0]], g.Oi[idx[0]], opt.matte, aov);
                break;  // the two triangles of a micropolygon do not overlap
              }
            }
          }
      }
    }
}

void SampleBuffer::set_solids(const SolidTable* solids) {
  solid_filter_.reset();
  if (solids && !solids->empty()) solid_filter_ = std::make_shared<SolidFilter>(solids);
}

void SampleBuffer::apply_solids(std::vector<int32_t>& list) const {
  if (!solid_filter_) return;
  bool any = false;
  for (int32_t f : list) any = any || pool_[f].solid;
  if (any) solid_filter_->keep_boundaries(list, [this](int32_t f) { return pool_[f].solid; });
}

void SampleBuffer::resolve() {
  if (!use_fragments_) return;
  std::vector<int32_t>& list = scratch_;
  for (size_t i = 0; i < head_.size(); ++i) {
    if (head_[i] < 0) {
      depth_[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    sorted_fragments(i, list);
    apply_solids(list);
    if (list.empty()) {
      depth_[i] = std::numeric_limits<float>::infinity();
      color_[i] = alpha_[i] = Color(0.0f);
      if (aov_floats_ > 0) std::fill_n(&aov_[i * aov_floats_], aov_floats_, 0.0f);
      continue;
    }
    const size_t used = composited_count(list);
    Color C(0.0f), A(0.0f), T(1.0f);
    float* aov = aov_floats_ > 0 ? &aov_[i * aov_floats_] : nullptr;
    if (aov) std::fill_n(aov, aov_floats_, 0.0f);
    for (size_t k = 0; k < used; ++k) {
      const int32_t fi = list[k];
      const Fragment& f = pool_[fi];
      Color O = glm::clamp(f.O, Color(0.0f), Color(1.0f));
      if (!f.matte) {
        C += T * f.C;
        A += T * O;
        // AOV values composite as Ci does (taken as premultiplied), with the mean
        // transmittance; an opaque nearest surface gives exactly its own values.
        if (aov) {
          const float t = (T.r + T.g + T.b) / 3.0f;
          const float* v = &frag_aov_[static_cast<size_t>(fi) * aov_floats_];
          for (int k = 0; k < aov_floats_; ++k) aov[k] += t * v[k];
        }
      }
      T *= Color(1.0f) - O;
    }
    color_[i] = C;
    alpha_[i] = A;
    depth_[i] = pool_[list.front()].z;
    for (size_t k = 1; k < list.size(); ++k)
      if (pool_[list[k]].z > depth_[i]) {
        behind(i, pool_[list[k]].z);
        break;
      }
  }
}

void SampleBuffer::sample_layers(size_t i, std::vector<int32_t>& list,
                                 std::vector<SampleLayer>& out) const {
  out.clear();
  if (!use_fragments_) {
    // The depth path keeps opaque surfaces only: alpha 1, or 0 for a matte one.
    if (depth_[i] != std::numeric_limits<float>::infinity())
      out.push_back({depth_[i], color_[i], Color(1.0f), alpha_[i] == Color(0.0f)});
    return;
  }
  sorted_fragments(i, list);
  apply_solids(list);
  const size_t used = composited_count(list);
  for (size_t k = 0; k < used; ++k) {
    const Fragment& f = pool_[list[k]];
    out.push_back({f.z, f.C, glm::clamp(f.O, Color(0.0f), Color(1.0f)), f.matte});
  }
}

}  // namespace reyes
