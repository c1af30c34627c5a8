#include "common/shading/noise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace reyes::shadeops {
namespace {

using u32 = uint32_t;

// Per-channel seeds: the three channels of point/color noise use unrelated lattices.
constexpr u32 kNoiseSeed[3] = {0x9e3779b9u, 0x7f4a7c15u, 0x94d049bbu};
constexpr u32 kCellSeed[3] = {0x3c6ef372u, 0xa54ff53au, 0x510e527fu};

// 0.5 / (the largest |raw perlin| any choice of gradients can give in that many
// dimensions), so that 0.5 + scale * raw stays in [0,1]. The bounds are the maxima over
// a cell of sum_corner weight * max_gradient (gradient . offset), found numerically:
// 0.5 (1D, at 0.5), 1 (2D, the centre), 1.0364 (3D), 1.5366 (4D).
constexpr float kScale[5] = {0.0f, 0.5f / 0.5f, 0.5f / 1.0f, 0.5f / 1.0364f, 0.5f / 1.5366f};

constexpr float kMaxCoord = 1073741824.0f;  // 2^30: floor() still fits an int

// A 32-bit integer mixer (the MurmurHash3 finalizer): a bijection with full avalanche.
inline u32 mix(u32 h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// Clamps to +-2^30 (NaN goes to one end). Written as a select of two non-constant values
// so that g++ keeps the loops branch-free (a constant arm gets jump-threaded).
inline float sane(float x) { return std::fabs(x) < kMaxCoord ? x : std::copysign(kMaxCoord, x); }
inline int floor_int(float x) {
  int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}
inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
inline float lerp(float a, float b, float t) { return a + t * (b - a); }

// One axis of a lattice cell: the fraction within it and the two corner coordinates.
struct Axis {
  float f;
  u32 i0, i1;
};
inline Axis axis(float x) {
  x = sane(x);
  int i = floor_int(x);
  return {x - static_cast<float>(i), static_cast<u32>(i), static_cast<u32>(i) + 1u};
}
// Rounded to the nearest integer, at least 1 (and at most 2^30).
inline int period_int(float p) {
  if (!(p >= 1.0f)) return 1;
  return p < kMaxCoord ? static_cast<int>(p + 0.5f) : static_cast<int>(kMaxCoord);
}
inline Axis axis_periodic(float x, float period) {
  x = sane(x);
  int i = floor_int(x), p = period_int(period);
  int r = i % p;
  r += r < 0 ? p : 0;
  return {x - static_cast<float>(i), static_cast<u32>(r), r + 1 == p ? 0u : static_cast<u32>(r + 1)};
}

// Gradients chosen by hash bits, dotted with the offset from the corner.
inline float grad1(u32 h, float x) {  // a slope uniform in [-1,1)
  return (static_cast<float>(h >> 8) * (2.0f / 16777216.0f) - 1.0f) * x;
}
inline float grad2(u32 h, float x, float y) {  // 8 directions of length sqrt 2
  // Diagonals (bit 2), or one axis (bit 3) times sqrt 2. The weights are arithmetic, not
  // selects of constants, which g++ would turn into branches.
  float u = (h & 1) ? -x : x, v = (h & 2) ? -y : y;
  float diag = static_cast<float>((h >> 2) & 1), yaxis = static_cast<float>((h >> 3) & 1);
  float axis_w = 1.41421356f * (1.0f - diag);
  return (diag + axis_w * (1.0f - yaxis)) * u + (diag + axis_w * yaxis) * v;
}
inline float grad3(u32 h, float x, float y, float z) {  // Perlin's 12 cube edges
  u32 b = h & 15;
  float u = b < 8 ? x : y;
  float v = b < 4 ? y : (b == 12 || b == 14 ? x : z);
  return ((b & 1) ? -u : u) + ((b & 2) ? -v : v);
}
inline float grad4(u32 h, float x, float y, float z, float t) {  // 32 hypercube edges
  u32 b = h & 31;
  float u = b < 24 ? x : y, v = b < 16 ? y : z, w = b < 8 ? z : t;
  return ((b & 1) ? -u : u) + ((b & 2) ? -v : v) + ((b & 4) ? -w : w);
}

// Raw gradient noise, 0 at lattice points; hz/hw are the hashes of the outer axes.
inline float perlin1(Axis x, u32 seed) {
  return lerp(grad1(mix(x.i0 + seed), x.f), grad1(mix(x.i1 + seed), x.f - 1.0f), fade(x.f));
}
inline float perlin2(Axis x, Axis y, u32 seed) {
  u32 h0 = mix(y.i0 + seed), h1 = mix(y.i1 + seed);
  float x1 = x.f - 1.0f, y1 = y.f - 1.0f, u = fade(x.f);
  float a = lerp(grad2(mix(x.i0 + h0), x.f, y.f), grad2(mix(x.i1 + h0), x1, y.f), u);
  float b = lerp(grad2(mix(x.i0 + h1), x.f, y1), grad2(mix(x.i1 + h1), x1, y1), u);
  return lerp(a, b, fade(y.f));
}
inline float square3(Axis x, Axis y, u32 hz, float z) {
  u32 h0 = mix(y.i0 + hz), h1 = mix(y.i1 + hz);
  float x1 = x.f - 1.0f, y1 = y.f - 1.0f, u = fade(x.f);
  float a = lerp(grad3(mix(x.i0 + h0), x.f, y.f, z), grad3(mix(x.i1 + h0), x1, y.f, z), u);
  float b = lerp(grad3(mix(x.i0 + h1), x.f, y1, z), grad3(mix(x.i1 + h1), x1, y1, z), u);
  return lerp(a, b, fade(y.f));
}
inline float perlin3(Axis x, Axis y, Axis z, u32 seed) {
  return lerp(square3(x, y, mix(z.i0 + seed), z.f), square3(x, y, mix(z.i1 + seed), z.f - 1.0f),
              fade(z.f));
}
inline float square4(Axis x, Axis y, u32 hz, float z, float t) {
  u32 h0 = mix(y.i0 + hz), h1 = mix(y.i1 + hz);
  float x1 = x.f - 1.0f, y1 = y.f - 1.0f, u = fade(x.f);
  float a = lerp(grad4(mix(x.i0 + h0), x.f, y.f, z, t), grad4(mix(x.i1 + h0), x1, y.f, z, t), u);
  float b = lerp(grad4(mix(x.i0 + h1), x.f, y1, z, t), grad4(mix(x.i1 + h1), x1, y1, z, t), u);
  return lerp(a, b, fade(y.f));
}
inline float cube4(Axis x, Axis y, Axis z, u32 hw, float t) {
  return lerp(square4(x, y, mix(z.i0 + hw), z.f, t), square4(x, y, mix(z.i1 + hw), z.f - 1.0f, t),
              fade(z.f));
}
inline float perlin4(Axis x, Axis y, Axis z, Axis w, u32 seed) {
  return lerp(cube4(x, y, z, mix(w.i0 + seed), w.f), cube4(x, y, z, mix(w.i1 + seed), w.f - 1.0f),
              fade(w.f));
}

// Raw noise at one point given its axes: dims 1..4.
inline float perlin(int dims, const Axis* a, u32 seed) {
  switch (dims) {
    case 1: return perlin1(a[0], seed);
    case 2: return perlin2(a[0], a[1], seed);
    case 3: return perlin3(a[0], a[1], a[2], seed);
    default: return perlin4(a[0], a[1], a[2], a[3], seed);
  }
}
inline float to_unit(float raw, float scale) {
  return std::min(1.0f, std::max(0.0f, 0.5f + scale * raw));
}
inline float cell_value(u32 h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }
inline u32 cell_hash(int dims, const float* p, u32 seed) {  // mix(x + mix(y + ... seed))
  u32 h = seed;
  for (int d = dims - 1; d >= 0; --d) h = mix(axis(p[d]).i0 + h);
  return h;
}

bool valid(int dims, int channels) { return dims >= 1 && dims <= 4 && channels >= 1; }
int channel_count(int channels) { return std::min(channels, 3); }

// The grid loops: one pass per channel, the dimension resolved outside the loop so that
// the body is straight-line code.
void noise_channel(int dims, const float* const* in, size_t n, u32 seed, float* out) {
  const float s = kScale[dims];
  const float *x = in[0], *y = dims > 1 ? in[1] : in[0], *z = dims > 2 ? in[2] : in[0],
              *w = dims > 3 ? in[3] : in[0];
  switch (dims) {
    case 1:
      for (size_t i = 0; i < n; ++i) out[i] = to_unit(perlin1(axis(x[i]), seed), s);
      break;
    case 2:
      for (size_t i = 0; i < n; ++i) out[i] = to_unit(perlin2(axis(x[i]), axis(y[i]), seed), s);
      break;
    case 3:
      for (size_t i = 0; i < n; ++i)
        out[i] = to_unit(perlin3(axis(x[i]), axis(y[i]), axis(z[i]), seed), s);
      break;
    default:
      for (size_t i = 0; i < n; ++i)
        out[i] = to_unit(perlin4(axis(x[i]), axis(y[i]), axis(z[i]), axis(w[i]), seed), s);
  }
}

void pnoise_channel(int dims, const float* const* in, const float* const* period, size_t n,
                    u32 seed, float* out) {
  const float s = kScale[dims];
  for (size_t i = 0; i < n; ++i) {
    Axis a[4];
    for (int d = 0; d < dims; ++d) a[d] = axis_periodic(in[d][i], period[d][i]);
    out[i] = to_unit(perlin(dims, a, seed), s);
  }
}

inline u32 cell_mix(float v, u32 h) { return mix(axis(v).i0 + h); }
void cellnoise_channel(int dims, const float* const* in, size_t n, u32 seed, float* out) {
  const float *x = in[0], *y = dims > 1 ? in[1] : in[0], *z = dims > 2 ? in[2] : in[0],
              *w = dims > 3 ? in[3] : in[0];
  switch (dims) {  // h = mix(x + mix(y + mix(z + ...))), as cell_hash
    case 1:
      for (size_t i = 0; i < n; ++i) out[i] = cell_value(cell_mix(x[i], seed));
      break;
    case 2:
      for (size_t i = 0; i < n; ++i) out[i] = cell_value(cell_mix(x[i], cell_mix(y[i], seed)));
      break;
    case 3:
      for (size_t i = 0; i < n; ++i)
        out[i] = cell_value(cell_mix(x[i], cell_mix(y[i], cell_mix(z[i], seed))));
      break;
    default:
      for (size_t i = 0; i < n; ++i)
        out[i] = cell_value(cell_mix(x[i], cell_mix(y[i], cell_mix(z[i], cell_mix(w[i], seed)))));
  }
}

}  // namespace

void noise(int dims, const float* const* in, size_t n, int channels, float* const* out) {
  if (!valid(dims, channels)) return;
  for (int c = 0; c < channel_count(channels); ++c) noise_channel(dims, in, n, kNoiseSeed[c], out[c]);
}

void pnoise(int dims, const float* const* in, const float* const* period, size_t n, int channels,
            float* const* out) {
  if (!valid(dims, channels)) return;
  for (int c = 0; c < channel_count(channels); ++c)
    pnoise_channel(dims, in, period, n, kNoiseSeed[c], out[c]);
}

void cellnoise(int dims, const float* const* in, size_t n, int channels, float* const* out) {
  if (!valid(dims, channels)) return;
  for (int c = 0; c < channel_count(channels); ++c) cellnoise_channel(dims, in, n, kCellSeed[c], out[c]);
}

float noise_at(int dims, const float* p, int channel) {
  if (dims < 1 || dims > 4 || channel < 0 || channel > 2) return 0.5f;
  Axis a[4];
  for (int d = 0; d < dims; ++d) a[d] = axis(p[d]);
  return to_unit(perlin(dims, a, kNoiseSeed[channel]), kScale[dims]);
}

float pnoise_at(int dims, const float* p, const float* period, int channel) {
  if (dims < 1 || dims > 4 || channel < 0 || channel > 2) return 0.5f;
  Axis a[4];
  for (int d = 0; d < dims; ++d) a[d] = axis_periodic(p[d], period[d]);
  return to_unit(perlin(dims, a, kNoiseSeed[channel]), kScale[dims]);
}

float cellnoise_at(int dims, const float* p, int channel) {
  if (dims < 1 || dims > 4 || channel < 0 || channel > 2) return 0.0f;
  return cell_value(cell_hash(dims, p, kCellSeed[channel]));
}

}  // namespace reyes::shadeops
