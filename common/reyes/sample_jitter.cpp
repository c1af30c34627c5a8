// Highway dynamic dispatch, as in claim_scan.cpp: compiled once per SIMD target.
// The order of these includes is Highway's rule, not the style's:
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/reyes/sample_jitter.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "common/core/sample_hash.h"
#include "common/reyes/sample_jitter.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace reyes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DU = hn::ScalableTag<uint32_t>;
using DF = hn::Rebind<float, DU>;
using DI = hn::Rebind<int32_t, DU>;
using VU = hn::Vec<DU>;

HWY_INLINE VU mix(VU h) {  // mix32, lane by lane
  const DU du;
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  h = hn::Mul(h, hn::Set(du, 0x7feb352dU));
  h = hn::Xor(h, hn::ShiftRight<15>(h));
  h = hn::Mul(h, hn::Set(du, 0x846ca68bU));
  return hn::Xor(h, hn::ShiftRight<16>(h));
}

HWY_INLINE VU combine(VU seed, VU v) {  // hash_combine
  return mix(hn::Xor(seed, hn::Add(v, hn::Set(DU(), 0x9e3779b9U))));
}

// to_unit_float of each lane's hash.
HWY_INLINE hn::Vec<DF> unit(VU h) {
  const DF df;
  const auto top = hn::BitCast(DI(), hn::ShiftRight<8>(h));  // 24 bits: exact as int and float
  return hn::Mul(hn::ConvertTo(df, top), hn::Set(df, 1.0f / 16777216.0f));
}

void PixelSamplePositions(uint32_t seed, int px, int py, int xs, int ys, int S, bool jitter,
                          const float* col, const float* row, float* x, float* y) {
  const DU du;
  const DF df;
  const int N = static_cast<int>(hn::Lanes(du));
  const uint32_t pixel =
      hash_combine(hash_combine(seed, static_cast<uint32_t>(px)), static_cast<uint32_t>(py));
  const auto fx = hn::Set(df, static_cast<float>(px)), fy = hn::Set(df, static_cast<float>(py));
  const auto nx = hn::Set(df, static_cast<float>(xs)), ny = hn::Set(df, static_cast<float>(ys));
  const auto half = hn::Set(df, 0.5f);
  for (int k = 0; k < S; k += N) {
    HWY_ALIGN float bx[64], by[64];  // a vector's worth (at most 16 lanes)
    auto jx = half, jy = half;
    if (jitter) {
      const VU h = combine(hn::Set(du, pixel), hn::Iota(du, static_cast<uint32_t>(k)));
      jx = unit(combine(h, hn::Zero(du)));
      jy = unit(combine(h, hn::Set(du, 1u)));
    }
    const auto cx = hn::LoadU(df, col + k), cy = hn::LoadU(df, row + k);
    hn::Store(hn::Add(fx, hn::Div(hn::Add(cx, jx), nx)), df, bx);
    hn::Store(hn::Add(fy, hn::Div(hn::Add(cy, jy), ny)), df, by);
    for (int l = 0; l < N && k + l < S; ++l) x[k + l] = bx[l], y[k + l] = by[l];
  }
}

}  // namespace reyes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reyes {

HWY_EXPORT(PixelSamplePositions);

void pixel_sample_positions(uint32_t seed, int px, int py, int xs, int ys, int S, bool jitter,
                            const float* col, const float* row, float* x, float* y) {
  HWY_DYNAMIC_DISPATCH(PixelSamplePositions)(seed, px, py, xs, ys, S, jitter, col, row, x, y);
}

}  // namespace reyes
#endif
