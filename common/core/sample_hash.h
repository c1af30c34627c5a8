#pragma once
// Deterministic random numbers: a pure function of (seed, pixel, sample index,
// dimension), never of a bucket, thread or worker. This is what makes a frame the same
// bytes for any bucket size, thread count or farm layout.
#include <cstdint>

namespace reyes {

inline uint32_t mix32(uint32_t h) {
  // lowbias32 finalizer (good avalanche, cheap).
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

inline uint32_t hash_combine(uint32_t seed, uint32_t v) { return mix32(seed ^ (v + 0x9e3779b9U)); }

// sample_hash in two parts, for loops over a pixel's samples: the pixel's, then a sample's.
inline uint32_t pixel_hash(uint32_t seed, int x, int y) {
  return hash_combine(hash_combine(seed, static_cast<uint32_t>(x)), static_cast<uint32_t>(y));
}
inline uint32_t sample_hash_in(uint32_t pixel, uint32_t index, uint32_t dim) {
  return hash_combine(hash_combine(pixel, index), dim);
}

inline uint32_t sample_hash(uint32_t seed, int x, int y, uint32_t index, uint32_t dim) {
  return sample_hash_in(pixel_hash(seed, x, y), index, dim);
}

// Uniform in [0, 1) with 24 bits, exactly representable in float.
inline float to_unit_float(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

}  // namespace reyes
