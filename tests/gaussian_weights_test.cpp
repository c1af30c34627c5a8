// The gaussian filter's SIMD weights (common/reyes/gaussian_weights.h) against the scalar
// loop they replace, bit for bit, on every SIMD target the binary carries, and against the
// exact gaussian.
#include "common/reyes/gaussian_weights.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace reyes {
namespace {

// The loop pixel_filter.cpp ran before (tabulated exp, linear interpolation).
float scalar_weight(const std::vector<float>& table, float h, float d) {
  const float inv_h2 = 1.0f / (h * h);
  const float u = d * d * inv_h2 * kGaussianSteps;
  const int k = std::min(static_cast<int>(u), kGaussianSteps);
  const float f = u - static_cast<float>(k);
  const float v = table[k] + f * (table[k + 1] - table[k]);
  return std::abs(d) > h ? 0.0f : v;
}

TEST(GaussianWeights, EveryTargetGivesTheScalarLoopsBits) {
  std::vector<float> table(kGaussianSteps + 2);
  for (int k = 0; k <= kGaussianSteps + 1; ++k)
    table[k] = std::exp(-2.0f * static_cast<float>(k) / kGaussianSteps);
  std::mt19937 rng(5);
  const auto targets = hwy::SupportedAndGeneratedTargets();
  size_t checked = 0;
  for (float h : {0.25f, 1.0f, 1.5f, 2.0f}) {
    std::uniform_real_distribution<float> off(-1.5f * h, 1.5f * h);
    for (size_t n : {1u, 7u, 16u, 37u, 1000u}) {
      std::vector<float> d(n);
      for (float& x : d) x = off(rng);
      d[0] = h, d[n - 1] = -h;  // the edges of the support
      for (int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        std::vector<float> w(n, -1.0f);
        gaussian_weights(table.data(), h, d.data(), w.data(), n);
        for (size_t i = 0; i < n; ++i) {
          const float want = scalar_weight(table, h, d[i]);
          ASSERT_EQ(std::memcmp(&w[i], &want, sizeof want), 0)
              << hwy::TargetName(target) << " h " << h << " d " << d[i];
          const float u = d[i] / h;
          if (std::abs(d[i]) <= h) EXPECT_NEAR(w[i], std::exp(-2.0f * u * u), 1e-6f);
        }
        ++checked;
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_EQ(checked, 4u * 5u * targets.size());
}

}  // namespace
}  // namespace reyes
