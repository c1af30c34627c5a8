// Highway dynamic dispatch, as in claim_scan.cpp: compiled once per SIMD target.
// The order of these includes is Highway's rule, not the style's:
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/reyes/gaussian_weights.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "common/reyes/gaussian_weights.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace reyes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One weight, as every lane computes it.
HWY_INLINE float weight(const float* table, float h, float inv_h2, float d) {
  const float u = d * d * inv_h2 * kGaussianSteps;
  const int k = static_cast<int>(std::clamp(u, 0.0f, float(kGaussianSteps)));
  const float f = u - static_cast<float>(k);
  const float v = table[k] + f * (table[k + 1] - table[k]);
  return std::abs(d) > h ? 0.0f : v;
}

void GaussianWeights(const float* table, float h, const float* d, float* w, size_t n) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const size_t N = hn::Lanes(df);
  const float inv_h2 = 1.0f / (h * h);
  const auto vinv = hn::Set(df, inv_h2), vsteps = hn::Set(df, float(kGaussianSteps));
  const auto vh = hn::Set(df, h), zero = hn::Zero(df);
  size_t i = 0;
  for (; i + N <= n; i += N) {
    const auto x = hn::LoadU(df, d + i);
    const auto u = hn::Mul(hn::Mul(hn::Mul(x, x), vinv), vsteps);
    // u is at least 0; clamped, its integer part is the scalar's min(int(u), steps).
    const auto k = hn::ConvertTo(di, hn::Min(hn::Max(u, zero), vsteps));
    const auto f = hn::Sub(u, hn::ConvertTo(df, k));
    const auto t0 = hn::GatherIndex(df, table, k);
    const auto t1 = hn::GatherIndex(df, table + 1, k);
    const auto v = hn::Add(t0, hn::Mul(f, hn::Sub(t1, t0)));
    hn::StoreU(hn::IfThenZeroElse(hn::Gt(hn::Abs(x), vh), v), df, w + i);
  }
  for (; i < n; ++i) w[i] = weight(table, h, inv_h2, d[i]);
}

}  // namespace reyes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reyes {

HWY_EXPORT(GaussianWeights);

void gaussian_weights(const float* table, float h, const float* d, float* w, size_t n) {
  HWY_DYNAMIC_DISPATCH(GaussianWeights)(table, h, d, w, n);
}

}  // namespace reyes
#endif
