// The resolve (common/reyes/resolve.h) against the filter's definition written out plainly:
// every output pixel is the weighted mean of the samples of its neighbourhood, each weight
// the product of the separable 1-D weights at the sample's offset from the pixel centre,
// summed in the order of the neighbours' rows, columns and samples (products in float, sums in
// double). Bit for bit (its strata masks skip only samples that weigh nothing), on every SIMD
// target the binary carries (the gaussian's weights are vectorized: gaussian_weights.h), for
// filters of one and two pixels' reach and for sample counts past the 64 the masks hold.
#include "common/reyes/resolve.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstring>
#include <random>
#include <vector>

#include "common/reyes/pixel_filter.h"

namespace reyes {
namespace {

constexpr int kBucket = 16;

// A grid of 12 x 12 micropolygons of random colours, its vertices jittered, over part of
// the bucket (so some pixels are partly covered and some not at all).
Grid random_grid(std::mt19937& rng) {
  std::uniform_real_distribution<float> jitter(-0.3f, 0.3f), colour(0.0f, 1.0f);
  Grid g;
  g.nu = g.nv = 12;
  for (int j = 0; j <= g.nv; ++j)
    for (int i = 0; i <= g.nu; ++i) {
      g.raster.push_back(Vec3(1.5f + i + jitter(rng), 2.5f + j + jitter(rng), 5.0f + 0.1f * i));
      g.Ci.push_back(Color(colour(rng), colour(rng), colour(rng)));
      g.Oi.push_back(Color(1.0f));
    }
  return g;
}

// The filter's definition, with the weights filter_weights_1d gives one offset at a time.
std::vector<float> plain_resolve(const SampleBuffer& sb, const FilterSpec& f) {
  const SampleLayout& L = sb.layout();
  const int A = filter_apron(f), S = L.per_pixel();
  std::vector<float> rgba;
  for (int y = 0; y < kBucket; ++y)
    for (int x = 0; x < kBucket; ++x) {
      double sum[5] = {0, 0, 0, 0, 0};
      for (int qy = y - A; qy <= y + A; ++qy)
        for (int qx = x - A; qx <= x + A; ++qx)
          for (int k = 0; k < S; ++k) {
            const size_t i = L.pixel_base(qx, qy) + k;
            const float dx = sb.x()[i] - (float(x) + 0.5f), dy = sb.y()[i] - (float(y) + 0.5f);
            float wx, wy;
            filter_weights_1d(f.kind, f.xwidth, &dx, &wx, 1);
            filter_weights_1d(f.kind, f.ywidth, &dy, &wy, 1);
            const float w = wx * wy;
            if (w == 0.0f) continue;
            const Color &c = sb.color(i), &a = sb.alpha(i);
            sum[4] += w;
            sum[0] += w * c.r, sum[1] += w * c.g, sum[2] += w * c.b;
            sum[3] += w * ((double(a.r) + a.g + a.b) / 3.0);
          }
      for (int c = 0; c < 4; ++c) rgba.push_back(static_cast<float>(sum[c] * (1.0 / sum[4])));
    }
  return rgba;
}

TEST(Resolve, EveryTargetGivesTheFiltersDefinitionBitForBit) {
  const auto targets = hwy::SupportedAndGeneratedTargets();
  std::mt19937 rng(3);
  size_t checked = 0;
  const FilterSpec filters[] = {{FilterKind::Gaussian, 2, 2},
                                {FilterKind::CatmullRom, 3, 3},
                                {FilterKind::Sinc, 4, 4},
                                {FilterKind::Box, 1, 1}};
  for (const FilterSpec& f : filters)
    for (auto [xs, ys] : {std::pair{4, 4}, std::pair{3, 5}, std::pair{9, 9}}) {
      const int A = filter_apron(f);
      const SampleLayout layout{{-A, -A, kBucket + A, kBucket + A}, xs, ys};
      SampleBuffer sb(layout, true, 7, false, Limits{});
      sb.insert(random_grid(rng), SampleBuffer::InsertOptions{});
      const std::vector<float> want = plain_resolve(sb, f);
      for (int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        const Tile tile = resolve_tile(sb, {0, 0, kBucket, kBucket}, f);
        ASSERT_EQ(tile.rgba.size(), want.size());
        for (size_t i = 0; i < want.size(); ++i)
          ASSERT_EQ(std::memcmp(&tile.rgba[i], &want[i], sizeof(float)), 0)
              << hwy::TargetName(target) << " filter " << int(f.kind) << " samples " << xs << "x"
              << ys << " value " << i << ": " << tile.rgba[i] << " vs " << want[i];
        ++checked;
      }
    }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_EQ(checked, 12 * targets.size());
}

}  // namespace
}  // namespace reyes
