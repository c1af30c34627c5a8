#pragma once
// The Shading Language's noise functions over whole grids (structure of arrays):
//   noise(p)            Perlin's improved gradient noise (2002: quintic fade, hashed
//                       gradients), mapped to the RenderMan convention: values in [0,1],
//                       0.5 at every integer lattice point, mean 0.5, C2 smooth; most
//                       values fall in [0.25,0.75], as with PRMan's and Aqsis's noise.
//   pnoise(p, period)   the same noise with the lattice wrapped per axis, so that
//                       pnoise(p + period) == pnoise(p); each period is rounded to the
//                       nearest integer and is at least 1 (Aqsis rounds the same way).
//   cellnoise(p)        constant on each unit cell (the floor of every coordinate),
//                       pseudo-random in [0,1).
// In 1, 2, 3 or 4 dimensions ("float t" is the 4th), with 1 channel (float noise) or 3
// decorrelated channels (point/vector/color noise); channel 0 of the triple form equals
// the float form. Lattice values come from an integer hash of the cell coordinates (no
// permutation table, no state), so every machine computes the same values. Coordinates
// beyond +-2^30 are clamped there (NaN too).
#include <cstddef>

namespace reyes::shadeops {

// in[d][i] for d < dims (1..4); out[c][i] for c < channels (1 or 3).
void noise(int dims, const float* const* in, size_t n, int channels, float* const* out);
void pnoise(int dims, const float* const* in, const float* const* period, size_t n, int channels,
            float* const* out);
void cellnoise(int dims, const float* const* in, size_t n, int channels, float* const* out);

// One point; the same values as the grid forms. p[d] for d < dims; channel 0..2.
float noise_at(int dims, const float* p, int channel);
float pnoise_at(int dims, const float* p, const float* period, int channel);
float cellnoise_at(int dims, const float* p, int channel);

}  // namespace reyes::shadeops
