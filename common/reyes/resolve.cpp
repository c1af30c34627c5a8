#include "common/reyes/resolve.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>

#include "common/reyes/pixel_filter.h"

namespace reyes {

namespace {

// A pixel's depth from the depths of its own samples (Hider "depthfilter"): the nearest, the
// farthest, the mean of those that see a surface, or (midpoint) the nearest midpoint.
float pixel_depth(const SampleBuffer& sb, size_t first, int count, DepthFilter f) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float lo = kInf, hi = -kInf;
  double sum = 0;
  int seen = 0;
  for (int k = 0; k < count; ++k) {
    const float z = sb.filtered_depth(first + k);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
    if (z != kInf) sum += z, ++seen;
  }
  switch (f) {
    case DepthFilter::Max:
      return hi;
    case DepthFilter::Average:
      return seen ? static_cast<float>(sum / seen) : kInf;
    case DepthFilter::Min:
    case DepthFilter::Midpoint:
      break;
  }
  return lo;
}

// Separable weights, computed once per sample: x(t)[i] is the weight of sample i for the
// output column t - apron pixels right of its own, y(t)[i] likewise for rows. Stored a tap
// at a time, so the weights of a pixel's samples for one output pixel are contiguous.
struct SampleWeights {
  int apron, taps;
  size_t count;
  // count * taps each, every value written before it is read (no zero fill first: at 32x32
  // pixels of 4x4 samples and 3 taps they are 440 KB a bucket).
  std::unique_ptr<float[]> wx, wy;
  // With at most 64 samples a pixel: reach[tx * taps + ty] has bit k set unless sample k
  // of every pixel weighs 0 for the output pixel at that offset (outside the filter's
  // support: a narrow filter reaches part of a neighbour's strata only). Empty: all weigh.
  std::vector<uint64_t> reach;
  const float* x(int t) const { return wx.get() + size_t(t) * count; }
  const float* y(int t) const { return wy.get() + size_t(t) * count; }
};

// Which of the n strata along an axis can hold a sample within the filter's half-width h of
// the centre of the output pixel `offset` pixels away: sample_positions keeps stratum s's
// samples in [s / n, (s + 1) / n] of their pixel (a margin covers the rounding).
std::vector<bool> strata_reached(int n, int offset, float h) {
  std::vector<bool> r(n);
  const double centre = offset + 0.5, m = 1e-3;
  for (int s = 0; s < n; ++s)
    r[s] = double(s) / n - centre <= h + m && double(s + 1) / n - centre >= -h - m;
  return r;
}

std::vector<uint64_t> reach_masks(const SampleLayout& L, const FilterSpec& filter, int apron) {
  const int taps = 2 * apron + 1;
  std::vector<uint64_t> reach(taps * taps, 0);
  for (int tx = 0; tx < taps; ++tx) {
    const std::vector<bool> cols = strata_reached(L.xs, tx - apron, 0.5f * filter.xwidth);
    for (int ty = 0; ty < taps; ++ty) {
      const std::vector<bool> rows = strata_reached(L.ys, ty - apron, 0.5f * filter.ywidth);
      for (int k = 0; k < L.per_pixel(); ++k)
        if (cols[k % L.xs] && rows[k / L.xs]) reach[tx * taps + ty] |= uint64_t(1) << k;
    }
  }
  return reach;
}

SampleWeights sample_weights(const SampleBuffer& sb, const FilterSpec& filter) {
  const SampleLayout& L = sb.layout();
  const int S = L.per_pixel();
  SampleWeights W{filter_apron(filter), 2 * filter_apron(filter) + 1, L.count(), {}, {}, {}};
  const size_t n = W.count * W.taps;
  W.wx = std::make_unique_for_overwrite<float[]>(n);
  W.wy = std::make_unique_for_overwrite<float[]>(n);
  const PixelRect& R = L.region;
  for (int t = 0; t < W.taps; ++t)  // the offsets first, then their weights at once
    for (int qy = R.y0; qy < R.y1; ++qy)
      for (int qx = R.x0; qx < R.x1; ++qx) {
        const size_t base = L.pixel_base(qx, qy);
        const float cx = qx + (t - W.apron) + 0.5f, cy = qy + (t - W.apron) + 0.5f;
        for (int k = 0; k < S; ++k) {
          W.wx[t * W.count + base + k] = sb.x()[base + k] - cx;
          W.wy[t * W.count + base + k] = sb.y()[base + k] - cy;
        }
      }
  filter_weights_1d(filter.kind, filter.xwidth, W.wx.get(), W.wx.get(), n);
  filter_weights_1d(filter.kind, filter.ywidth, W.wy.get(), W.wy.get(), n);
  if (S <= 64) W.reach = reach_masks(L, filter, W.apron);
  return W;
}

// The mean of each sample's alpha channels (in double, as it is weighted).
std::unique_ptr<double[]> alpha_means(const SampleBuffer& sb) {
  const size_t n = sb.layout().count();
  auto a = std::make_unique_for_overwrite<double[]>(n);
  for (size_t i = 0; i < n; ++i) {
    const Color& al = sb.alpha(i);
    a[i] = (double(al.r) + al.g + al.b) / 3.0;
  }
  return a;
}

// The weighted sums over the samples around output pixel (x, y): sum[0..3] colour and
// alpha, sum[4] the weights, aov[] the AOV floats. Samples are visited in a fixed order and
// a zero weight adds nothing (not even a NaN colour's), without a branch per sample (the
// sums start at +0, so adding +0 leaves them exactly as they are).
void filter_sums(const SampleBuffer& sb, const SampleWeights& W, const double* alpha, int x, int y,
                 double sum[5], std::vector<double>& aov) {
  const SampleLayout& L = sb.layout();
  const int S = L.per_pixel(), F = sb.aov_floats();
  for (int qy = y - W.apron; qy <= y + W.apron; ++qy)
    for (int qx = x - W.apron; qx <= x + W.apron; ++qx) {
      const size_t base = L.pixel_base(qx, qy);
      // This output pixel seen from the sample's pixel: offset x - qx in [-apron, apron].
      const float* wx = W.x(x - qx + W.apron) + base;
      const float* wy = W.y(y - qy + W.apron) + base;
      const Color* c = &sb.color(base);
      const double* a = &alpha[base];
      auto add = [&](int k) {
        const float w = wx[k] * wy[k];
        const bool on = w != 0.0f;
        sum[4] += w;
        sum[0] += on ? w * c[k].r : 0.0f;  // products in float, sums in double
        sum[1] += on ? w * c[k].g : 0.0f;
        sum[2] += on ? w * c[k].b : 0.0f;
        sum[3] += on ? w * a[k] : 0.0;
      };
      if (!W.reach.empty())  // only the strata that can weigh something here, in order
        for (uint64_t m = W.reach[(x - qx + W.apron) * W.taps + y - qy + W.apron]; m; m &= m - 1)
          add(std::countr_zero(m));
      else
        for (int k = 0; k < S; ++k) add(k);
      if (F == 0) continue;
      for (int k = 0; k < S; ++k) {
        const float w = wx[k] * wy[k];
        if (w == 0.0f) continue;
        for (int f = 0; f < F; ++f) aov[f] += w * sb.aov(base + k)[f];
      }
    }
}

}  // namespace

Tile resolve_tile(const SampleBuffer& sb, const PixelRect& bucket, const FilterSpec& filter,
                  DepthFilter depth_filter) {
  Tile tile;
  tile.rect = bucket;
  tile.rgba.assign(tile.pixels() * 4, 0.0f);
  tile.z.assign(tile.pixels(), std::numeric_limits<float>::infinity());
  const int F = sb.aov_floats();
  tile.aov_floats = F;
  tile.aov.assign(tile.pixels() * F, 0.0f);
  std::vector<double> aov_sum(F);
  const SampleLayout& L = sb.layout();
  const int S = L.per_pixel();
  const float hx = 0.5f * filter.xwidth, hy = 0.5f * filter.ywidth;
  const bool tiny = hx < 0.5f / L.xs && hy < 0.5f / L.ys;  // narrower than a stratum
  const SampleWeights W = tiny ? SampleWeights{} : sample_weights(sb, filter);
  const std::unique_ptr<double[]> alpha = tiny ? nullptr : alpha_means(sb);
  size_t out = 0;
  for (int y = bucket.y0; y < bucket.y1; ++y)
    for (int x = bucket.x0; x < bucket.x1; ++x, ++out) {
      const float cx = x + 0.5f, cy = y + 0.5f;
      double sum[5] = {0, 0, 0, 0, 0};
      std::fill(aov_sum.begin(), aov_sum.end(), 0.0);
      // Depth: from the samples inside the pixel itself.
      const size_t own = L.pixel_base(x, y);
      const float depth = pixel_depth(sb, own, S, depth_filter);
      if (!tiny) filter_sums(sb, W, alpha.get(), x, y, sum, aov_sum);
      double wsum = sum[4], r = sum[0], g = sum[1], b = sum[2], a = sum[3];
      if (tiny || std::abs(wsum) < 1e-12) {
        // A filter narrower than the sample spacing: the nearest sample to the centre.
        size_t best = own;
        float bd = std::numeric_limits<float>::infinity();
        for (int k = 0; k < S; ++k) {
          float dx = sb.x()[own + k] - cx, dy = sb.y()[own + k] - cy;
          if (dx * dx + dy * dy < bd) bd = dx * dx + dy * dy, best = own + k;
        }
        const Color& c = sb.color(best);
        const Color& al = sb.alpha(best);
        wsum = 1;
        r = c.r, g = c.g, b = c.b, a = (double(al.r) + al.g + al.b) / 3.0;
        for (int f = 0; f < F; ++f) aov_sum[f] = sb.aov(best)[f];
      }
      const double inv = 1.0 / wsum;
      tile.rgba[out * 4 + 0] = static_cast<float>(r * inv);
      tile.rgba[out * 4 + 1] = static_cast<float>(g * inv);
      tile.rgba[out * 4 + 2] = static_cast<float>(b * inv);
      tile.rgba[out * 4 + 3] = static_cast<float>(a * inv);
      tile.z[out] = depth;
      for (int f = 0; f < F; ++f) tile.aov[out * F + f] = static_cast<float>(aov_sum[f] * inv);
    }
  return tile;
}

}  // namespace reyes
