// Highway dynamic dispatch: this file is compiled once per SIMD target (foreach_target.h
// includes it again for each), and HWY_DYNAMIC_DISPATCH picks the best one the CPU runs.
// The order of these includes is Highway's rule, not the style's:
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/reyes/claim_scan.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include <cstring>

#include "common/reyes/claim_scan.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace reyes::raster::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(float);

// An edge's constants in vectors, made once per row.
struct EdgeV {
  V ax, ay, dx, dy;
  bool positive;
  explicit EdgeV(const EdgeF& e)
      : ax(hn::Set(D(), e.ax)),
        ay(hn::Set(D(), e.ay)),
        dx(hn::Set(D(), e.dx)),
        dy(hn::Set(D(), e.dy)),
        positive(e.side > 0.0f) {}
  // v * side > 0, or v == 0 on the positive side: side is +1 or -1, so v >= 0 or v < 0.
  M claims(V x, V y) const {
    const V v = hn::Sub(hn::Mul(dx, hn::Sub(y, ay)), hn::Mul(dy, hn::Sub(x, ax)));
    return positive ? hn::Ge(v, hn::Zero(D())) : hn::Lt(v, hn::Zero(D()));
  }
};

struct BoxV {
  V x0, x1, y0, y1;
  explicit BoxV(const BoxF& b)
      : x0(hn::Set(D(), b.x0)),
        x1(hn::Set(D(), b.x1)),
        y0(hn::Set(D(), b.y0)),
        y1(hn::Set(D(), b.y1)) {}
  M holds(V x, V y) const {
    return hn::And(hn::And(hn::Ge(x, x0), hn::Le(x, x1)), hn::And(hn::Ge(y, y0), hn::Le(y, y1)));
  }
};

struct PairV {
  EdgeV diag, a1, b1, a2, b2;
  BoxV box1, box2;
  explicit PairV(const PairTest& t)
      : diag(t.diag), a1(t.a1), b1(t.b1), a2(t.a2), b2(t.b2), box1(t.box1), box2(t.box2) {}
  // Lanes claimed by the first triangle, and by the second, among `live`.
  void claims(M live, V x, V y, M& in1, M& in2) const {
    const M first = diag.claims(x, y);
    in1 = hn::And(hn::And(live, first),
                  hn::And(box1.holds(x, y), hn::And(a1.claims(x, y), b1.claims(x, y))));
    in2 = hn::And(hn::AndNot(first, live),
                  hn::And(box2.holds(x, y), hn::And(a2.claims(x, y), b2.claims(x, y))));
  }
};

HWY_INLINE uint64_t bits_of(M m) {
  const D d;
  uint8_t bytes[8] = {};
  hn::StoreMaskBits(d, m, bytes);
  uint64_t b;
  std::memcpy(&b, bytes, sizeof b);
  return hn::Lanes(d) >= 64 ? b : b & ((uint64_t(1) << hn::Lanes(d)) - 1);
}

// N floats from p (or fewer, padded with zeros, where fewer than N may be read).
HWY_INLINE V load(const float* p, size_t readable, size_t n) {
  const D d;
  if (hn::Lanes(d) <= readable) return hn::LoadU(d, p);
  HWY_ALIGN float b[kMaxLanes] = {};
  for (size_t l = 0; l < n && l < readable; ++l) b[l] = p[l];
  return hn::Load(d, b);
}

size_t ClaimRow(const PairTest& t, const RowRun& r, const ClaimList& out) {
  const D d;
  const size_t N = hn::Lanes(d);
  const PairV test(t);
  size_t count = 0;
  for (size_t p = 0; p < r.pixels; ++p) {
    if (r.c0[p] > r.c1[p]) continue;
    const V c0 = hn::Set(d, r.c0[p]), c1 = hn::Set(d, r.c1[p]);
    const size_t at = p * r.stride;
    for (size_t i = 0; i < r.n; i += N) {
      const size_t left = r.n - i;
      const V x = load(r.x + at + i, r.readable - at - i, left);
      const V y = load(r.y + at + i, r.readable - at - i, left);
      const V col = load(r.col + i, r.col_readable - i, left);
      const M live = hn::And(hn::FirstN(d, left), hn::And(hn::Ge(col, c0), hn::Le(col, c1)));
      M in1, in2;
      test.claims(live, x, y, in1, in2);
      const uint64_t first = bits_of(in1);
      for (uint64_t bits = first | bits_of(in2); bits; bits &= bits - 1) {
        const int m = __builtin_ctzll(bits);
        out.index[count] = static_cast<uint32_t>(at + i + m);
        out.first[count++] = static_cast<uint32_t>((first >> m) & 1);
      }
    }
  }
  return count;
}

}  // namespace reyes::raster::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reyes::raster {

HWY_EXPORT(ClaimRow);

size_t claim_row(const PairTest& t, const RowRun& run, const ClaimList& out) {
  return HWY_DYNAMIC_DISPATCH(ClaimRow)(t, run, out);
}

}  // namespace reyes::raster
#endif
