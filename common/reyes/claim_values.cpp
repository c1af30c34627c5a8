// Highway dynamic dispatch, as in claim_scan.cpp: compiled once per SIMD target.
// The order of these includes is Highway's rule, not the style's:
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/reyes/claim_values.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "common/reyes/claim_values.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace reyes::raster::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// As many lanes as doubles fit a vector; the floats, the claims' indexes and flags in as many.
using DD = hn::ScalableTag<double>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;
using VD = hn::Vec<DD>;
using VF = hn::Vec<DF>;

// A lane's value of t1 where it claims (mask m), else t2's.
HWY_INLINE VD pick(hn::Mask<DD> m, double a, double b) {
  return hn::IfThenElse(m, hn::Set(DD(), a), hn::Set(DD(), b));
}
HWY_INLINE VF pick(hn::Mask<DF> m, float a, float b) {
  return hn::IfThenElse(m, hn::Set(DF(), a), hn::Set(DF(), b));
}

// dx * (y - ay) - dy * (x - ax): Edge::canonical.
HWY_INLINE VD canonical(VD x, VD y, hn::Mask<DD> m, const double* e1, const double* e2) {
  const VD ax = pick(m, e1[0], e2[0]), ay = pick(m, e1[1], e2[1]);
  const VD dx = pick(m, e1[2], e2[2]), dy = pick(m, e1[3], e2[3]);
  return hn::Sub(hn::Mul(dx, hn::Sub(y, ay)), hn::Mul(dy, hn::Sub(x, ax)));
}

// Channel ch of l0 a + l1 b + l2 c (raster::blend) for vertices a b c of the first
// triangle's values v1 (lanes of mask m) or the second's v2; vertex a's exactly where the
// triangle's three vertices are equal (same1, same2).
HWY_INLINE VF blend(hn::Mask<DF> m, VF l0, VF l1, VF l2, const float* const (&v1)[3],
                    const float* const (&v2)[3], bool same1, bool same2, int ch) {
  const VF va = pick(m, v1[0][ch], v2[0][ch]), vb = pick(m, v1[1][ch], v2[1][ch]);
  const VF vc = pick(m, v1[2][ch], v2[2][ch]);
  if (same1 && same2) return va;
  const VF mixed = hn::Add(hn::Add(hn::Mul(l0, va), hn::Mul(l1, vb)), hn::Mul(l2, vc));
  if (!same1 && !same2) return mixed;
  return hn::IfThenElse(same1 ? m : hn::Not(m), va, mixed);
}

void ClaimValues(const TriangleValues& t1, const TriangleValues& t2, const float* x, const float* y,
                 const ClaimList& claims, size_t count, bool colours, bool opacities,
                 const ClaimValueArrays& out) {
  const DD dd;
  const DF df;
  const DI di;
  const size_t N = hn::Lanes(dd);
  const VF one = hn::Set(df, 1.0f);
  for (size_t h = 0; h < count; h += N) {
    // Lanes past the last claim read sample 0 (always there) and are never used.
    const auto live = hn::FirstN(di, count - h);
    const auto index =
        hn::IfThenElseZero(live, hn::LoadU(di, reinterpret_cast<const int32_t*>(claims.index + h)));
    const VF flag =
        hn::ConvertTo(df, hn::LoadU(di, reinterpret_cast<const int32_t*>(claims.first + h)));
    const hn::Mask<DF> mf = hn::Gt(flag, hn::Zero(df));
    const hn::Mask<DD> md = hn::Gt(hn::PromoteTo(dd, flag), hn::Zero(dd));
    const VD px = hn::PromoteTo(dd, hn::GatherIndex(df, x, index));
    const VD py = hn::PromoteTo(dd, hn::GatherIndex(df, y, index));
    const VD e01 = canonical(px, py, md, t1.e01, t2.e01);
    const VD e12 = canonical(px, py, md, t1.e12, t2.e12);
    const VF l2 = hn::DemoteTo(df, hn::Mul(e01, pick(md, t1.inv01, t2.inv01)));
    const VF l0 = hn::DemoteTo(df, hn::Mul(e12, pick(md, t1.inv12, t2.inv12)));
    const VF l1 = hn::Sub(hn::Sub(one, l0), l2);
    const VF z = hn::Add(hn::Add(hn::Mul(l0, pick(mf, t1.P[0][2], t2.P[0][2])),
                                 hn::Mul(l1, pick(mf, t1.P[1][2], t2.P[1][2]))),
                         hn::Mul(l2, pick(mf, t1.P[2][2], t2.P[2][2])));
    hn::StoreU(l0, df, out.l0 + h);
    hn::StoreU(l1, df, out.l1 + h);
    hn::StoreU(l2, df, out.l2 + h);
    hn::StoreU(z, df, out.z + h);
    for (int ch = 0; ch < 3 && colours; ++ch)
      hn::StoreU(blend(mf, l0, l1, l2, t1.C, t2.C, t1.same_C, t2.same_C, ch), df, out.C[ch] + h);
    for (int ch = 0; ch < 3 && opacities; ++ch)
      hn::StoreU(blend(mf, l0, l1, l2, t1.O, t2.O, t1.same_O, t2.same_O, ch), df, out.O[ch] + h);
  }
}

}  // namespace reyes::raster::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reyes::raster {

HWY_EXPORT(ClaimValues);

void claim_values(const TriangleValues& t1, const TriangleValues& t2, const float* x,
                  const float* y, const ClaimList& claims, size_t count, bool colours,
                  bool opacities, const ClaimValueArrays& out) {
  HWY_DYNAMIC_DISPATCH(ClaimValues)(t1, t2, x, y, claims, count, colours, opacities, out);
}

}  // namespace reyes::raster
#endif
