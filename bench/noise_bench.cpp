// Shading-language noise over one grid of 1024 points (a 32 x 32 patch of a surface):
// points per second of 3D float noise (the grid kernel, and one point at a time for
// comparison), 3D colour noise, and 4 octaves of fractal noise built on the grid kernel.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "common/shading/noise.h"

namespace reyes::shadeops {
namespace {

constexpr size_t kGrid = 1024;

struct Grid {
  std::vector<float> x, y, z;
  Grid() : x(kGrid), y(kGrid), z(kGrid) {
    for (size_t i = 0; i < kGrid; ++i) {  // a slanted patch, 0.11 units between points
      x[i] = 0.11f * float(i % 32) + 3.3f;
      y[i] = 0.11f * float(i / 32) - 1.7f;
      z[i] = 0.05f * x[i] + 0.02f * y[i] + 0.5f;
    }
  }
};

void BM_Noise3D(benchmark::State& state) {
  Grid g;
  const float* in[3] = {g.x.data(), g.y.data(), g.z.data()};
  std::vector<float> out(kGrid);
  float* o[1] = {out.data()};
  for (auto _ : state) {
    noise(3, in, kGrid, 1, o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kGrid);
}
BENCHMARK(BM_Noise3D);

void BM_Noise3DPointAtATime(benchmark::State& state) {
  Grid g;
  std::vector<float> out(kGrid);
  for (auto _ : state) {
    for (size_t i = 0; i < kGrid; ++i) {
      float p[3] = {g.x[i], g.y[i], g.z[i]};
      out[i] = noise_at(3, p, 0);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kGrid);
}
BENCHMARK(BM_Noise3DPointAtATime);

void BM_ColorNoise3D(benchmark::State& state) {
  Grid g;
  const float* in[3] = {g.x.data(), g.y.data(), g.z.data()};
  std::vector<float> r(kGrid), gr(kGrid), b(kGrid);
  float* o[3] = {r.data(), gr.data(), b.data()};
  for (auto _ : state) {
    noise(3, in, kGrid, 3, o);
    benchmark::DoNotOptimize(b.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kGrid);
}
BENCHMARK(BM_ColorNoise3D);

// sum over octaves o < 4 of 0.5^o * (noise(2^o p) - 0.5): what a shader's fBm loop does,
// including scaling the coordinates each octave.
void BM_Fractal4Octaves3D(benchmark::State& state) {
  Grid g;
  std::vector<float> sx(kGrid), sy(kGrid), sz(kGrid), octave(kGrid), sum(kGrid);
  const float* in[3] = {sx.data(), sy.data(), sz.data()};
  float* o[1] = {octave.data()};
  for (auto _ : state) {
    std::fill(sum.begin(), sum.end(), 0.0f);
    float freq = 1.0f, amp = 1.0f;
    for (int k = 0; k < 4; ++k, freq *= 2.0f, amp *= 0.5f) {
      for (size_t i = 0; i < kGrid; ++i) sx[i] = g.x[i] * freq, sy[i] = g.y[i] * freq, sz[i] = g.z[i] * freq;
      noise(3, in, kGrid, 1, o);
      for (size_t i = 0; i < kGrid; ++i) sum[i] += amp * (octave[i] - 0.5f);
    }
    benchmark::DoNotOptimize(sum.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kGrid);
}
BENCHMARK(BM_Fractal4Octaves3D);

}  // namespace
}  // namespace reyes::shadeops
