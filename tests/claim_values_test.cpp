// The claimed samples' values in SIMD (common/reyes/claim_values.h) against the scalar hider's
// arithmetic they stand for, bit for bit, on every SIMD target the binary carries, for any
// number of claims (the vectors' tails) and either triangle of a pair.
#include "common/reyes/claim_values.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstring>
#include <random>
#include <vector>

namespace reyes::raster {
namespace {

// The scalar hider's values (Edge::canonical, raster::blend), as it computed them per sample.
struct Want {
  float l0, l1, l2, z, C[3], O[3];
};

Want reference(const TriangleValues& t, float x, float y) {
  auto canonical = [&](const double* e) { return e[2] * (y - e[1]) - e[3] * (x - e[0]); };
  Want w;
  w.l2 = static_cast<float>(canonical(t.e01) * t.inv01);
  w.l0 = static_cast<float>(canonical(t.e12) * t.inv12);
  w.l1 = 1.0f - w.l0 - w.l2;
  w.z = w.l0 * t.P[0][2] + w.l1 * t.P[1][2] + w.l2 * t.P[2][2];
  for (int ch = 0; ch < 3; ++ch) {
    w.C[ch] = t.same_C ? t.C[0][ch] : w.l0 * t.C[0][ch] + w.l1 * t.C[1][ch] + w.l2 * t.C[2][ch];
    w.O[ch] = t.same_O ? t.O[0][ch] : w.l0 * t.O[0][ch] + w.l1 * t.O[1][ch] + w.l2 * t.O[2][ch];
  }
  return w;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A triangle's values and the vertex data they point at.
struct Triangle {
  float P[3][3], C[3][3], O[3][3];
  TriangleValues t{};
};

void random_triangle(std::mt19937& rng, Triangle& tri) {
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  TriangleValues& t = tri.t;
  for (double* e : {t.e01, t.e12})
    for (int k = 0; k < 4; ++k) e[k] = u(rng);  // float-valued, as raster positions are
  t.inv01 = 1.0 / (u(rng) + 7.0), t.inv12 = 1.0 / (u(rng) - 7.0);
  for (int k = 0; k < 3; ++k) {
    tri.P[k][0] = u(rng), tri.P[k][1] = u(rng), tri.P[k][2] = 5.0f + u(rng);
    for (int ch = 0; ch < 3; ++ch) tri.C[k][ch] = u(rng), tri.O[k][ch] = 0.5f + u(rng) / 8.0f;
    t.P[k] = tri.P[k], t.C[k] = tri.C[k], t.O[k] = tri.O[k];
  }
  t.same_C = std::uniform_int_distribution<int>(0, 3)(rng) == 0;
  t.same_O = std::uniform_int_distribution<int>(0, 1)(rng) == 0;
}

TEST(ClaimValues, EveryTargetGivesTheScalarHidersBits) {
  std::mt19937 rng(11);
  const auto targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  std::uniform_real_distribution<float> pos(-4.0f, 4.0f);
  size_t checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Triangle tri1, tri2;
    random_triangle(rng, tri1);
    random_triangle(rng, tri2);
    const TriangleValues &t1 = tri1.t, &t2 = tri2.t;
    const size_t samples = 64, count = 1 + trial % 40;
    std::vector<float> x(samples), y(samples);
    for (size_t i = 0; i < samples; ++i) x[i] = pos(rng), y[i] = pos(rng);
    // Claims padded as the hider pads them (claim_values.h): 16 entries past the last.
    std::vector<uint32_t> index(count + 16, 0), first(count + 16, 0);
    for (size_t h = 0; h < count; ++h) {
      index[h] = std::uniform_int_distribution<uint32_t>(0, samples - 1)(rng);
      first[h] = std::uniform_int_distribution<uint32_t>(0, 1)(rng);
    }
    for (int64_t target : targets) {
      hwy::SetSupportedTargetsForTest(target);
      std::vector<float> v(10 * (count + 16), -1.0f);
      const size_t s = count + 16;
      const ClaimValueArrays out{v.data(),
                                 v.data() + s,
                                 v.data() + 2 * s,
                                 v.data() + 3 * s,
                                 {v.data() + 4 * s, v.data() + 5 * s, v.data() + 6 * s},
                                 {v.data() + 7 * s, v.data() + 8 * s, v.data() + 9 * s}};
      claim_values(t1, t2, x.data(), y.data(), {index.data(), first.data()}, count, true, true,
                   out);
      for (size_t h = 0; h < count; ++h) {
        const Want w = reference(first[h] ? t1 : t2, x[index[h]], y[index[h]]);
        const float got[10] = {out.l0[h],   out.l1[h],   out.l2[h],   out.z[h],    out.C[0][h],
                               out.C[1][h], out.C[2][h], out.O[0][h], out.O[1][h], out.O[2][h]};
        const float want[10] = {w.l0,   w.l1,   w.l2,   w.z,    w.C[0],
                                w.C[1], w.C[2], w.O[0], w.O[1], w.O[2]};
        for (int k = 0; k < 10; ++k)
          ASSERT_TRUE(same_bits(got[k], want[k]))
              << hwy::TargetName(target) << " trial " << trial << " claim " << h << " value " << k
              << ": " << got[k] << " vs " << want[k];
      }
      ++checked;
    }
  }
  hwy::SetSupportedTargetsForTest(0);  // back to what the CPU supports
  std::printf("%zu runs checked on %zu targets\n", checked, targets.size());
}

}  // namespace
}  // namespace reyes::raster
