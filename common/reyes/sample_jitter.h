#pragma once
// A pixel's stratified, jittered sample positions (sample_positions in sample_buffer.h),
// several samples at a time in SIMD (Highway, dynamic dispatch). Sample k lies in stratum
// (k % xs, k / xs) at p + (stratum + jitter) / n per axis, its jitter from sample_hash
// (seed, pixel, k, 0 or 1) (or 0.5 without jitter): the same integer hashing and float
// arithmetic as one sample at a time, so every target gives the same bits.
#include <cstddef>
#include <cstdint>

namespace reyes {

// col[k], row[k]: sample k's stratum column and row (as floats), k < S; x and y get the
// S positions of pixel (px, py).
void pixel_sample_positions(uint32_t seed, int px, int py, int xs, int ys, int S, bool jitter,
                            const float* col, const float* row, float* x, float* y);

}  // namespace reyes
