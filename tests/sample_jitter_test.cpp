// The SIMD sample positions (common/reyes/sample_jitter.h) against the one-sample-at-a-time
// formula, bit for bit, on every SIMD target the binary carries.
#include "common/reyes/sample_jitter.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstring>
#include <vector>

#include "common/core/sample_hash.h"

namespace reyes {
namespace {

TEST(SampleJitter, EveryTargetPutsEachSampleWhereTheFormulaDoes) {
  const auto targets = hwy::SupportedAndGeneratedTargets();
  size_t checked = 0;
  for (auto [xs, ys] : {std::pair{1, 1}, std::pair{4, 4}, std::pair{3, 5}, std::pair{9, 9}})
    for (bool jitter : {true, false})
      for (auto [px, py] : {std::pair{0, 0}, std::pair{-3, 7}, std::pair{1919, 1079}}) {
        const int S = xs * ys;
        std::vector<float> col(S + 16), row(S + 16);
        for (int k = 0; k < S; ++k) col[k] = float(k % xs), row[k] = float(k / xs);
        for (int64_t target : targets) {
          hwy::SetSupportedTargetsForTest(target);
          std::vector<float> x(S, -1.0f), y(S, -1.0f);
          pixel_sample_positions(12345u, px, py, xs, ys, S, jitter, col.data(), row.data(),
                                 x.data(), y.data());
          for (int k = 0; k < S; ++k) {
            const float jx = jitter ? to_unit_float(sample_hash(12345u, px, py, k, 0)) : 0.5f;
            const float jy = jitter ? to_unit_float(sample_hash(12345u, px, py, k, 1)) : 0.5f;
            const float wx = px + (k % xs + jx) / xs, wy = py + (k / xs + jy) / ys;
            ASSERT_EQ(std::memcmp(&x[k], &wx, sizeof wx), 0) << hwy::TargetName(target) << k;
            ASSERT_EQ(std::memcmp(&y[k], &wy, sizeof wy), 0) << hwy::TargetName(target) << k;
          }
          ++checked;
        }
      }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_EQ(checked, 4 * 2 * 3 * targets.size());
}

}  // namespace
}  // namespace reyes
