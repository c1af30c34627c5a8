// The hider's SIMD edge tests (common/reyes/claim_scan.h) against the scalar rule they stand
// for, on every SIMD target the binary carries: the same samples claimed, by the same
// triangle, in the same order, whatever the target, the run length or where the arrays end.
#include "common/reyes/claim_scan.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <random>
#include <vector>

namespace reyes::raster {
namespace {

// The rule in plain scalar float, as the hider wrote it before it was vectorized.
bool claims(const EdgeF& e, float x, float y) {
  const float v = e.dx * (y - e.ay) - e.dy * (x - e.ax);
  return (v * e.side > 0.0f) || (v == 0.0f && e.side > 0.0f);
}
bool holds(const BoxF& b, float x, float y) {
  return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
}

struct Claim {
  uint32_t index, first;
  bool operator==(const Claim&) const = default;
};

std::vector<Claim> reference(const PairTest& t, const RowRun& r) {
  std::vector<Claim> out;
  for (size_t p = 0; p < r.pixels; ++p)
    for (size_t i = 0; i < r.n; ++i) {
      const float x = r.x[p * r.stride + i], y = r.y[p * r.stride + i], c = r.col[i];
      if (c < r.c0[p] || c > r.c1[p]) continue;
      const bool first = claims(t.diag, x, y);
      const bool in1 = first && holds(t.box1, x, y) && claims(t.a1, x, y) && claims(t.b1, x, y);
      const bool in2 = !first && holds(t.box2, x, y) && claims(t.a2, x, y) && claims(t.b2, x, y);
      if (in1 || in2) out.push_back(Claim{uint32_t(p * r.stride + i), in1 ? 1u : 0u});
    }
  return out;
}

// Sample positions on a coarse lattice, so that many lie exactly on the edges (whose ends
// are lattice points too): the ties are where the rule is easiest to get wrong.
float lattice(std::mt19937& rng, float lo, float hi) {
  return lo + (hi - lo) * float(std::uniform_int_distribution<int>(0, 16)(rng)) / 16.0f;
}

struct P {
  float x, y;
};

// The edge p-q in canonical order (the lexicographically smaller end first), on the side of
// `opposite`, as the hider sets its triangles up.
EdgeF edge(P p, P q, P opposite) {
  if (q.x < p.x || (q.x == p.x && q.y < p.y)) std::swap(p, q);
  const EdgeF e{p.x, p.y, q.x - p.x, q.y - p.y, 1.0f};
  const float ref = e.dx * (opposite.y - e.ay) - e.dy * (opposite.x - e.ax);
  return {e.ax, e.ay, e.dx, e.dy, ref > 0.0f ? 1.0f : -1.0f};
}

BoxF bound(P a, P b, P c) {
  return {std::min({a.x, b.x, c.x}), std::max({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}),
          std::max({a.y, b.y, c.y})};
}

// A quad a b c d as its triangles a b c and a c d (sharing the diagonal a-c), or one of them.
PairTest random_pair(std::mt19937& rng, bool lone) {
  auto point = [&] { return P{lattice(rng, 0, 4), lattice(rng, 0, 4)}; };
  const P a = point(), b = point(), c = point(), d = point();
  PairTest t{edge(a, c, b), edge(a, b, c),  edge(b, c, a), edge(c, d, a),
             edge(d, a, c), bound(a, b, c), bound(a, c, d)};
  if (lone) t.box2 = {1, 0, 1, 0};
  return t;
}

TEST(ClaimScan, EveryTargetClaimsWhatTheScalarRuleClaims) {
  std::mt19937 rng(7);
  const auto targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  size_t checked = 0, claimed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const size_t pixels = 1 + trial % 5, per_pixel = 1 + (trial * 7) % 37, xs = 1 + trial % 6;
    const size_t n = per_pixel - (trial * 3) % (per_pixel / 2 + 1);
    // Exactly as many floats as the row needs: the last pixel's run ends the arrays.
    std::vector<float> x((pixels - 1) * per_pixel + n), y(x.size()), col(n);
    for (size_t i = 0; i < x.size(); ++i) x[i] = lattice(rng, 0, 4), y[i] = lattice(rng, 0, 4);
    for (size_t i = 0; i < n; ++i) col[i] = float(i % xs);
    std::vector<float> c0(pixels), c1(pixels);
    for (size_t p = 0; p < pixels; ++p) {  // one in eight empty
      const bool empty = std::uniform_int_distribution<int>(0, 7)(rng) == 0;
      c0[p] = empty ? float(xs) : float(std::uniform_int_distribution<int>(0, int(xs) / 2)(rng));
      c1[p] = float(std::uniform_int_distribution<int>(int(xs) / 2, int(xs) - 1)(rng));
    }
    const RowRun run{x.data(), y.data(),  col.data(), c0.data(), c1.data(),
                     pixels,   per_pixel, n,          x.size(),  col.size()};
    const PairTest t = random_pair(rng, trial % 3 == 0);
    const std::vector<Claim> want = reference(t, run);
    claimed += want.size();
    for (int64_t target : targets) {
      hwy::SetSupportedTargetsForTest(target);
      std::vector<uint32_t> index(pixels * n), first(pixels * n);
      const size_t found = claim_row(t, run, {index.data(), first.data()});
      ASSERT_EQ(found, want.size()) << hwy::TargetName(target) << " trial " << trial;
      for (size_t h = 0; h < found; ++h)
        EXPECT_EQ((Claim{index[h], first[h]}), want[h])
            << hwy::TargetName(target) << " trial " << trial << " claim " << h;
      ++checked;
    }
  }
  hwy::SetSupportedTargetsForTest(0);  // back to what the CPU supports
  std::printf("%zu runs checked on %zu targets, %zu claims\n", checked, targets.size(), claimed);
  EXPECT_GT(claimed, 5000u) << "the trials must claim samples to test anything";
}

}  // namespace
}  // namespace reyes::raster
