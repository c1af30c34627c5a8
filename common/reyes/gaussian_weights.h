#pragma once
// The gaussian pixel filter's weights of many offsets at once, in SIMD (Highway, dynamic
// dispatch): exp(-2 u) at u = (d / h)^2 from a table of kGaussianSteps + 2 entries (entry k
// is exp(-2 k / kGaussianSteps)), interpolated linearly; 0 beyond the half-width h. Every
// lane does the scalar arithmetic, in the same order and without fused multiply-adds, so
// every target gives the bits the scalar loop did (pixel_filter.cpp made them before).
#include <cstddef>

namespace reyes {

constexpr int kGaussianSteps = 1024;

// w[i] for d[i], i < n (w may alias d); `table` as above; h > 0.
void gaussian_weights(const float* table, float h, const float* d, float* w, size_t n);

}  // namespace reyes
