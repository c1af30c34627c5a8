// Highway dynamic dispatch, as in claim_scan.cpp: compiled once per SIMD target.
// The order of these includes is Highway's rule, not the style's:
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/reyes/filter_row.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include <bit>

#include "common/reyes/filter_row.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace reyes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DD = hn::ScalableTag<double>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;
using DL = hn::Rebind<int64_t, DD>;
using VD = hn::Vec<DD>;

// The running sums of one vector of output pixels.
struct Sums {
  VD r, g, b, a, w;
};

// Adds sample k of each lane's neighbour (lane l's at offset l * S from `first`).
HWY_INLINE void add(const FilterRowInput& in, size_t first, const float* wx, const float* wy,
                    hn::Vec<DI> lanes, hn::Vec<DL> lanes64, int k, Sums& s) {
  const DD dd;
  const DF df;
  const DI di;
  const auto idx = hn::Add(lanes, hn::Set(di, k));
  const auto w = hn::Mul(hn::GatherIndex(df, wx, idx), hn::GatherIndex(df, wy, idx));
  const auto on = hn::Ne(w, hn::Zero(df));
  const VD wd = hn::PromoteTo(dd, w);
  s.w = hn::Add(s.w, wd);
  const float* c = in.color + 3 * first;
  const auto idx3 = hn::Add(hn::Add(idx, idx), idx);
  auto channel = [&](int ch) {  // products in float, sums in double
    const auto cv = hn::GatherIndex(df, c + ch, idx3);
    return hn::PromoteTo(dd, hn::IfThenElseZero(on, hn::Mul(w, cv)));
  };
  s.r = hn::Add(s.r, channel(0));
  s.g = hn::Add(s.g, channel(1));
  s.b = hn::Add(s.b, channel(2));
  const VD a = hn::GatherIndex(dd, in.alpha + first, hn::Add(lanes64, hn::Set(DL(), k)));
  s.a = hn::Add(s.a, hn::IfThenElseZero(hn::Ne(wd, hn::Zero(dd)), hn::Mul(wd, a)));
}

int FilterRowSums(const FilterRowInput& in, int x, int y, int n, double* sums) {
  const DD dd;
  const int N = static_cast<int>(hn::Lanes(dd));
  const int S = in.layout.per_pixel();
  const auto lanes = hn::Mul(hn::Iota(DI(), 0), hn::Set(DI(), S));
  const auto lanes64 = hn::Mul(hn::Iota(DL(), 0), hn::Set(DL(), S));
  const int A = in.apron;
  int done = 0;
  for (; done + N <= n; done += N) {
    const int x0 = x + done;  // lane l: output pixel x0 + l
    Sums s{hn::Zero(dd), hn::Zero(dd), hn::Zero(dd), hn::Zero(dd), hn::Zero(dd)};
    for (int qy = y - A; qy <= y + A; ++qy)
      for (int j = 0; j <= 2 * A; ++j) {  // neighbour x0 + l - A + j, offset tx = 2A - j
        const int tx = 2 * A - j, ty = y - qy + A;
        const size_t first = in.layout.pixel_base(x0 - A + j, qy);
        const float* wx = in.wx + size_t(tx) * in.count + first;
        const float* wy = in.wy + size_t(ty) * in.count + first;
        for (uint64_t m = in.reach[tx * in.taps + ty]; m; m &= m - 1)
          add(in, first, wx, wy, lanes, lanes64, std::countr_zero(m), s);
      }
    HWY_ALIGN double r[8], g[8], b[8], a[8], w[8];
    hn::Store(s.r, dd, r), hn::Store(s.g, dd, g), hn::Store(s.b, dd, b);
    hn::Store(s.a, dd, a), hn::Store(s.w, dd, w);
    for (int l = 0; l < N; ++l) {
      double* o = sums + 5 * (done + l);
      o[0] = r[l], o[1] = g[l], o[2] = b[l], o[3] = a[l], o[4] = w[l];
    }
  }
  return done;
}

}  // namespace reyes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reyes {

HWY_EXPORT(FilterRowSums);

int filter_row_sums(const FilterRowInput& in, int x, int y, int n, double* sums) {
  return HWY_DYNAMIC_DISPATCH(FilterRowSums)(in, x, y, n, sums);
}

}  // namespace reyes
#endif
