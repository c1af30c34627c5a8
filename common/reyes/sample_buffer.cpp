#include "common/reyes/sample_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/diagnostics.h"
#include "common/core/sample_hash.h"

namespace reyes {

void sample_positions(const SampleLayout& L, bool jitter, uint32_t seed, std::vector<float>& x,
                      std::vector<float>& y) {
  x.resize(L.count());
  y.resize(L.count());
  const int S = L.per_pixel();
  for (int py = L.region.y0; py < L.region.y1; ++py)
    for (int px = L.region.x0; px < L.region.x1; ++px) {
      size_t base = L.pixel_base(px, py);
      for (int k = 0; k < S; ++k) {
        int sx = k % L.xs, sy = k / L.xs;
        float jx = jitter ? to_unit_float(sample_hash(seed, px, py, k, 0)) : 0.5f;
        float jy = jitter ? to_unit_float(sample_hash(seed, px, py, k, 1)) : 0.5f;
        x[base + k] = px + (sx + jx) / L.xs;
        y[base + k] = py + (sy + jy) / L.ys;
      }
    }
}

SampleBuffer::SampleBuffer(const SampleLayout& layout, bool jitter, uint32_t seed,
                           bool use_fragments, const Limits& limits)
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
  depth_.assign(n, std::numeric_limits<float>::infinity());
  color_.assign(n, Color(0.0f));
  alpha_.assign(n, Color(0.0f));
  if (use_fragments) {
    head_.assign(n, -1);
    count_.assign(n, 0);
  }
}

size_t SampleBuffer::memory_bytes() const {
  return x_.capacity() * 2 * sizeof(float) + depth_.capacity() * sizeof(float) +
         (color_.capacity() + alpha_.capacity()) * sizeof(Color) + head_.capacity() * 4 +
         count_.capacity() * 2 + pool_.capacity() * sizeof(Fragment);
}

void SampleBuffer::write(size_t i, float z, const Color& C, const Color& O, bool matte) {
  ++stats_.sample_hits;
  if (!use_fragments_) {
    if (z < depth_[i]) {  // strict: the first of equal depths wins, as in the A-buffer
      depth_[i] = z;
      color_[i] = matte ? Color(0.0f) : C;
      alpha_[i] = matte ? Color(0.0f) : Color(1.0f);
    }
    return;
  }
  if (count_[i] >= limits_.max_fragments_per_sample) {
    ++stats_.fragments_dropped;
    return;
  }
  if (static_cast<long long>(pool_.size() + 1) * static_cast<long long>(sizeof(Fragment)) >
      limits_.max_bucket_bytes)
    throw LimitError("transparent layers need more than limit \"bucketmemory\" (" +
                     std::to_string(limits_.max_bucket_bytes >> 20) + " MiB) in one bucket");
  pool_.push_back(Fragment{z, order_++, head_[i], matte, C, O});
  head_[i] = static_cast<int32_t>(pool_.size() - 1);
  ++count_[i];
}

namespace {

// Barycentric blend that returns the shared value exactly when all three agree, so an
// opaque surface gives an opacity of exactly 1 (and the A-buffer matches the depth path).
inline Color blend(const Color& a, const Color& b, const Color& c, float l0, float l1, float l2) {
  if (a == b && b == c) return a;
  return l0 * a + l1 * b + l2 * c;
}

// An edge function with a canonical vertex order (lexicographically smaller endpoint
// first), so the edge shared by two triangles gives exactly opposite values on both sides
// and every sample on it is claimed once. Set up once per triangle, evaluated per sample.
struct Edge {
  double ax, ay, dx, dy;
  Edge(float x0, float y0, float x1, float y1) {
    if (x1 < x0 || (x1 == x0 && y1 < y0)) {
      std::swap(x0, x1);
      std::swap(y0, y1);
    }
    ax = x0, ay = y0, dx = double(x1) - x0, dy = double(y1) - y0;
  }
  // The same value whichever triangle asks.
  double canonical(double px, double py) const { return dx * (py - ay) - dy * (px - ax); }
};

}  // namespace

void SampleBuffer::insert(const Grid& g, const InsertOptions& opt) {
  const bool matte = opt.matte, smooth = opt.smooth;
  const double near_clip = opt.near_clip, far_clip = opt.far_clip;
  const int w = g.nu + 1;
  const PixelRect& R = layout_.region;
  const int S = layout_.per_pixel();
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const int ia = j * w + i, ib = ia + 1, ic = ia + w, id = ic + 1;
      const Vec3 &a = g.raster[ia], &b = g.raster[ib], &c = g.raster[ic], &d = g.raster[id];
      if (!is_finite(a) || !is_finite(b) || !is_finite(c) || !is_finite(d)) continue;
      float zmin = std::min({a.z, b.z, c.z, d.z}), zmax = std::max({a.z, b.z, c.z, d.z});
      if (zmax < near_clip || zmin > far_clip) continue;
      float x0 = std::min({a.x, b.x, c.x, d.x}), x1 = std::max({a.x, b.x, c.x, d.x});
      float y0 = std::min({a.y, b.y, c.y, d.y}), y1 = std::max({a.y, b.y, c.y, d.y});
      if (x1 < R.x0 || y1 < R.y0 || x0 >= R.x1 || y0 >= R.y1) continue;
      if (opt.backface_cull) {
        // Camera-space facing of the micropolygon from its diagonals.
        Vec3 n = glm::cross(g.P[id] - g.P[ia], g.P[ic] - g.P[ib]);
        if (glm::dot(n, g.Ng[ia]) < 0) n = -n;  // orient like the grid's normal
        const Vec3 view = opt.perspective ? g.P[ia] : Vec3(0.0f, 0.0f, 1.0f);
        if (glm::dot(n, view) > 0) continue;
      }
      ++stats_.micropolygons;
      const int px0 = std::max(R.x0, static_cast<int>(std::floor(x0)));
      const int px1 = std::min(R.x1 - 1, static_cast<int>(std::floor(x1)));
      const int py0 = std::max(R.y0, static_cast<int>(std::floor(y0)));
      const int py1 = std::min(R.y1 - 1, static_cast<int>(std::floor(y1)));
      const int tris[2][3] = {{ia, ib, id}, {ia, id, ic}};
      for (const auto& t : tris) {
        const Vec3 &v0 = g.raster[t[0]], &v1 = g.raster[t[1]], &v2 = g.raster[t[2]];
        const Edge E01(v0.x, v0.y, v1.x, v1.y), E12(v1.x, v1.y, v2.x, v2.y), E20(v2.x, v2.y, v0.x, v0.y);
        // Each edge's value at the opposite vertex: its sign says which side is inside.
        const double e01_2 = E01.canonical(v2.x, v2.y), e12_0 = E12.canonical(v0.x, v0.y),
                     e20_1 = E20.canonical(v1.x, v1.y);
        if (e01_2 == 0.0 || e12_0 == 0.0 || e20_1 == 0.0) continue;  // degenerate
        const float tx0 = std::min({v0.x, v1.x, v2.x}), tx1 = std::max({v0.x, v1.x, v2.x});
        const float ty0 = std::min({v0.y, v1.y, v2.y}), ty1 = std::max({v0.y, v1.y, v2.y});
        const int qx0 = std::max(px0, static_cast<int>(std::floor(tx0)));
        const int qx1 = std::min(px1, static_cast<int>(std::floor(tx1)));
        const int qy0 = std::max(py0, static_cast<int>(std::floor(ty0)));
        const int qy1 = std::min(py1, static_cast<int>(std::floor(ty1)));
        const double inv01 = 1.0 / e01_2, inv12 = 1.0 / e12_0;
        for (int py = qy0; py <= qy1; ++py)
          for (int px = qx0; px <= qx1; ++px) {
            const size_t base = layout_.pixel_base(px, py);
            for (int k = 0; k < S; ++k) {
              const size_t si = base + k;
              const float sx = x_[si], sy = y_[si];
              if (sx < tx0 || sx > tx1 || sy < ty0 || sy > ty1) continue;
              const double e01 = E01.canonical(sx, sy);
              const double e12 = E12.canonical(sx, sy);
              const double e20 = E20.canonical(sx, sy);
              // Inside: same side as the opposite vertex; on the edge, the side where the
              // canonical edge function is positive takes the sample.
              auto in = [](double e, double ref) { return e * ref > 0.0 || (e == 0.0 && ref > 0.0); };
              if (!in(e01, e01_2) || !in(e12, e12_0) || !in(e20, e20_1)) continue;
              const float l2 = static_cast<float>(e01 * inv01), l0 = static_cast<float>(e12 * inv12);
              const float l1 = 1.0f - l0 - l2;
              const float z = l0 * v0.z + l1 * v1.z + l2 * v2.z;
              if (z < near_clip || z > far_clip) continue;
              if (smooth) {
                Color C = blend(g.Ci[t[0]], g.Ci[t[1]], g.Ci[t[2]], l0, l1, l2);
                Color O = blend(g.Oi[t[0]], g.Oi[t[1]], g.Oi[t[2]], l0, l1, l2);
                write(si, z, C, O, matte);
              } else {
                write(si, z, g.Ci[ia], g.Oi[ia], matte);
              }
            }
          }
      }
    }
}

void SampleBuffer::resolve() {
  if (!use_fragments_) return;
  const float threshold = limits_.othreshold;
  std::vector<const Fragment*> list;
  for (size_t i = 0; i < head_.size(); ++i) {
    if (head_[i] < 0) continue;
    list.clear();
    for (int32_t f = head_[i]; f >= 0; f = pool_[f].next) list.push_back(&pool_[f]);
    std::sort(list.begin(), list.end(), [](const Fragment* a, const Fragment* b) {
      return a->z < b->z || (a->z == b->z && a->order < b->order);
    });
    Color C(0.0f), A(0.0f), T(1.0f);
    for (const Fragment* f : list) {
      Color O = glm::clamp(f->O, Color(0.0f), Color(1.0f));
      if (!f->matte) {
        C += T * f->C;
        A += T * O;
      }
      T *= Color(1.0f) - O;
      if (1.0f - std::max({T.r, T.g, T.b}) >= threshold) break;
    }
    color_[i] = C;
    alpha_[i] = A;
    depth_[i] = list.front()->z;
  }
}

}  // namespace reyes
