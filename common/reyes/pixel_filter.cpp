#include "common/reyes/pixel_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/reyes/gaussian_weights.h"

namespace reyes {

namespace {

float catmull_rom_1d(float x) {  // support [-2, 2]
  x = std::abs(x);
  if (x < 1) return 1.5f * x * x * x - 2.5f * x * x + 1.0f;
  if (x < 2) return -0.5f * x * x * x + 2.5f * x * x - 4.0f * x + 2.0f;
  return 0.0f;
}

float mitchell_1d(float x) {  // B = C = 1/3, support [-2, 2]
  constexpr float B = 1.0f / 3.0f, C = 1.0f / 3.0f;
  x = std::abs(x);
  if (x < 1)
    return ((12 - 9 * B - 6 * C) * x * x * x + (-18 + 12 * B + 6 * C) * x * x + (6 - 2 * B)) / 6.0f;
  if (x < 2)
    return ((-B - 6 * C) * x * x * x + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x +
            (8 * B + 24 * C)) /
           6.0f;
  return 0.0f;
}

float sinc_1d(float x) {
  if (std::abs(x) < 1e-6f) return 1.0f;
  float px = static_cast<float>(3.14159265358979323846) * x;
  return std::sin(px) / px;
}

}  // namespace

float filter_weight_1d(FilterKind kind, float d, float width) {
  const float h = 0.5f * width;
  if (std::abs(d) > h) return 0.0f;
  switch (kind) {
    case FilterKind::Box:
      return 1.0f;
    case FilterKind::Triangle:
      return 1.0f - std::abs(d) / h;
    case FilterKind::Gaussian: {
      float x = d / h;
      return std::exp(-2.0f * x * x);
    }
    case FilterKind::CatmullRom:
      return catmull_rom_1d(2.0f * d / h);
    case FilterKind::Sinc:
      return sinc_1d(d);
    case FilterKind::Mitchell:
      return mitchell_1d(2.0f * d / h);
  }
  return 0.0f;
}

void filter_weights_1d(FilterKind kind, float width, const float* d, float* w, size_t n) {
  if (kind != FilterKind::Gaussian) {
    for (size_t i = 0; i < n; ++i) w[i] = filter_weight_1d(kind, d[i], width);
    return;
  }
  // exp(-2 u) at u = (d / h)^2 in [0, 1], tabulated at 1/kGaussianSteps and interpolated
  // linearly: within 5e-7 of the exact value (its second derivative is at most 4), float
  // rounding's size, for a fraction of an exp per weight.
  // Made once per process (a constant, not state): every bucket's resolve asks for it.
  static const std::array<float, kGaussianSteps + 2> table = [] {
    std::array<float, kGaussianSteps + 2> t;
    for (int k = 0; k <= kGaussianSteps + 1; ++k)
      t[k] = std::exp(-2.0f * static_cast<float>(k) / kGaussianSteps);
    return t;
  }();
  gaussian_weights(table.data(), 0.5f * width, d, w, n);
}

float filter_weight(const FilterSpec& f, float dx, float dy) {
  return filter_weight_1d(f.kind, dx, f.xwidth) * filter_weight_1d(f.kind, dy, f.ywidth);
}

int filter_apron(const FilterSpec& f) {
  float h = 0.5f * std::max(f.xwidth, f.ywidth);
  return std::max(0, static_cast<int>(std::ceil(h - 0.5f)));
}

}  // namespace reyes
