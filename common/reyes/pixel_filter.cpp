#include "common/reyes/pixel_filter.h"

#include <cmath>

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
            (8 * B + 24 * C)) / 6.0f;
  return 0.0f;
}

float sinc_1d(float x) {
  if (std::abs(x) < 1e-6f) return 1.0f;
  float px = static_cast<float>(3.14159265358979323846) * x;
  return std::sin(px) / px;
}

}  // namespace

float filter_weight(const FilterSpec& f, float dx, float dy) {
  const float hx = 0.5f * f.xwidth, hy = 0.5f * f.ywidth;
  if (std::abs(dx) > hx || std::abs(dy) > hy) return 0.0f;
  switch (f.kind) {
    case FilterKind::Box:
      return 1.0f;
    case FilterKind::Triangle:
      return (1.0f - std::abs(dx) / hx) * (1.0f - std::abs(dy) / hy);
    case FilterKind::Gaussian: {
      float x = dx / hx, y = dy / hy;
      return std::exp(-2.0f * (x * x + y * y));
    }
    case FilterKind::CatmullRom:
      return catmull_rom_1d(2.0f * dx / hx) * catmull_rom_1d(2.0f * dy / hy);
    case FilterKind::Sinc:
      return sinc_1d(dx) * sinc_1d(dy);
    case FilterKind::Mitchell:
      return mitchell_1d(2.0f * dx / hx) * mitchell_1d(2.0f * dy / hy);
  }
  return 0.0f;
}

int filter_apron(const FilterSpec& f) {
  float h = 0.5f * std::max(f.xwidth, f.ywidth);
  return std::max(0, static_cast<int>(std::ceil(h - 0.5f)));
}

}  // namespace reyes
