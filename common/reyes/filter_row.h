#pragma once
// The resolve's weighted sums (resolve.cpp) for several output pixels of a row at once, in
// SIMD (Highway, dynamic dispatch): each lane is one output pixel and visits its
// neighbours' samples in the order the scalar loop does (rows of neighbours, then columns,
// then the strata its reach mask names), with the same arithmetic (products in float, sums
// in double, a zero weight adding +0), so every lane's sums are the scalar loop's bits.
#include <cstddef>
#include <cstdint>

#include "common/reyes/sample_buffer.h"

namespace reyes {

// What the sums read: the separable weights tap by tap (tap t of sample i at t * count + i),
// the reach masks (reach[tx * taps + ty]: the strata that can weigh for that offset), each
// sample's colour (3 floats) and alpha mean, and the layout of the samples.
struct FilterRowInput {
  const float *wx, *wy;
  const uint64_t* reach;
  int apron, taps;
  size_t count;
  const float* color;
  const double* alpha;
  SampleLayout layout;
};

// The sums (colour r g b, alpha, weight) of output pixels x, x + 1, ... of row y into
// sums[5 * p ...], as many as fit whole vectors within n pixels; returns how many (the rest
// are the caller's).
int filter_row_sums(const FilterRowInput& in, int x, int y, int n, double* sums);

}  // namespace reyes
