#include "common/shading/color_space.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace reyes::shadeops {
namespace {

// ---- The linear maps, derived at compile time in double precision ----------------------

struct Mat3 {
  double m[3][3];
};

constexpr Mat3 inverse(const Mat3& a) {
  const auto& m = a.m;
  double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  double inv_det = 1.0 / (m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02);
  Mat3 r{};
  r.m[0][0] = c00 * inv_det;
  r.m[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv_det;
  r.m[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv_det;
  r.m[1][0] = c01 * inv_det;
  r.m[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv_det;
  r.m[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv_det;
  r.m[2][0] = c02 * inv_det;
  r.m[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv_det;
  r.m[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv_det;
  return r;
}

// Rec.709 / sRGB primaries and the D65 white point, as CIE xy chromaticities.
constexpr double kPrimary[3][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}};
constexpr double kWhiteX = 0.3127, kWhiteY = 0.3290;

// Columns are the primaries' XYZ, scaled so that rgb (1,1,1) maps to the white's XYZ (Y=1).
constexpr Mat3 rgb_to_xyz_matrix() {
  Mat3 p{};
  for (int j = 0; j < 3; ++j) {
    double x = kPrimary[j][0], y = kPrimary[j][1];
    p.m[0][j] = x / y;
    p.m[1][j] = 1.0;
    p.m[2][j] = (1.0 - x - y) / y;
  }
  const double white[3] = {kWhiteX / kWhiteY, 1.0, (1.0 - kWhiteX - kWhiteY) / kWhiteY};
  Mat3 pi = inverse(p);
  for (int j = 0; j < 3; ++j) {
    double s = pi.m[j][0] * white[0] + pi.m[j][1] * white[1] + pi.m[j][2] * white[2];
    for (int i = 0; i < 3; ++i) p.m[i][j] *= s;
  }
  return p;
}

// NTSC YIQ (the I and Q rows sum to 0, so greys have no chroma).
constexpr Mat3 kRgbToYiq = {{{0.299, 0.587, 0.114}, {0.596, -0.275, -0.321}, {0.212, -0.523, 0.311}}};
constexpr Mat3 kRgbToXyz = rgb_to_xyz_matrix();

struct FMat3 {
  float m[9];
};
constexpr FMat3 to_float(const Mat3& a) {
  FMat3 r{};
  for (int i = 0; i < 9; ++i) r.m[i] = static_cast<float>(a.m[i / 3][i % 3]);
  return r;
}
constexpr FMat3 kFRgbToXyz = to_float(kRgbToXyz), kFXyzToRgb = to_float(inverse(kRgbToXyz));
constexpr FMat3 kFRgbToYiq = to_float(kRgbToYiq), kFYiqToRgb = to_float(inverse(kRgbToYiq));

void apply(const FMat3& a, float* const* c, size_t n) {
  const float* m = a.m;
  float *r = c[0], *g = c[1], *b = c[2];
  for (size_t i = 0; i < n; ++i) {
    float x = r[i], y = g[i], z = b[i];
    r[i] = m[0] * x + m[1] * y + m[2] * z;
    g[i] = m[3] * x + m[4] * y + m[5] * z;
    b[i] = m[6] * x + m[7] * y + m[8] * z;
  }
}

// ---- xyY <-> XYZ -----------------------------------------------------------------------

constexpr float kTiny = 1e-12f;

void xyz_to_xyy(float* const* c, size_t n) {
  float *X = c[0], *Y = c[1], *Z = c[2];
  for (size_t i = 0; i < n; ++i) {
    float sum = X[i] + Y[i] + Z[i];
    bool black = !(std::fabs(sum) > kTiny);
    float inv = 1.0f / (black ? 1.0f : sum);
    float lum = Y[i];
    X[i] = black ? static_cast<float>(kWhiteX) : X[i] * inv;
    Y[i] = black ? static_cast<float>(kWhiteY) : lum * inv;
    Z[i] = lum;
  }
}

void xyy_to_xyz(float* const* c, size_t n) {
  float *x = c[0], *y = c[1], *lum = c[2];
  for (size_t i = 0; i < n; ++i) {
    bool degenerate = !(std::fabs(y[i]) > kTiny);
    float scale = degenerate ? 0.0f : lum[i] / (degenerate ? 1.0f : y[i]);
    float X = scale * x[i], Z = scale * (1.0f - x[i] - y[i]);
    x[i] = X;
    y[i] = lum[i];
    lum[i] = Z;
  }
}

// ---- Hue spaces (Foley & van Dam), one point at a time -------------------------------

struct Rgb {
  float r, g, b;
};

// Hue in [0,1) of an rgb whose largest component is mx, with chroma d > 0.
inline float hue(Rgb c, float mx, float d) {
  float sector = 4.0f, p = c.r, q = c.g;  // blue largest
  if (c.r >= mx) {
    sector = 0.0f, p = c.g, q = c.b;
  } else if (c.g >= mx) {
    sector = 2.0f, p = c.b, q = c.r;
  }
  float h = (sector + (p - q) / d) * (1.0f / 6.0f);
  if (h < 0.0f) h += 1.0f;
  return h < 1.0f ? h : 0.0f;
}

inline Rgb rgb_to_hsv(Rgb c) {
  float mx = std::max(c.r, std::max(c.g, c.b)), mn = std::min(c.r, std::min(c.g, c.b));
  float d = mx - mn;
  float s = (mx > 0.0f && d > 0.0f) ? d / mx : 0.0f;
  return {s > 0.0f ? hue(c, mx, d) : 0.0f, s, mx};
}

inline Rgb hsv_to_rgb(Rgb hsv) {
  float h = hsv.r - std::floor(hsv.r), s = hsv.g, v = hsv.b;
  if (!(h >= 0.0f && h < 1.0f)) h = 0.0f;  // NaN, or h just below an integer rounding up
  float h6 = 6.0f * h;
  int sector = std::min(static_cast<int>(h6), 5);
  float f = h6 - static_cast<float>(sector);
  float p = v * (1.0f - s), q = v * (1.0f - s * f), t = v * (1.0f - s * (1.0f - f));
  switch (sector) {  // with s == 0, p == q == t == v: grey
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

inline Rgb rgb_to_hsl(Rgb c) {
  float mx = std::max(c.r, std::max(c.g, c.b)), mn = std::min(c.r, std::min(c.g, c.b));
  float d = mx - mn, l = 0.5f * (mx + mn);
  if (!(d > 0.0f)) return {0.0f, 0.0f, l};  // grey, black, white
  float s = d / (l <= 0.5f ? mx + mn : 2.0f - mx - mn);
  return {hue(c, mx, d), s, l};
}

inline Rgb hsl_to_rgb(Rgb hsl) {  // through hsv
  float s = hsl.g, l = hsl.b;
  float v = l <= 0.5f ? l * (1.0f + s) : l + s - l * s;
  if (!(v > 0.0f)) return {0.0f, 0.0f, 0.0f};
  return hsv_to_rgb({hsl.r, (v - (2.0f * l - v)) / v, v});
}

template <Rgb (*F)(Rgb)>
void per_point(float* const* c, size_t n) {
  float *a = c[0], *b = c[1], *d = c[2];
  for (size_t i = 0; i < n; ++i) {
    Rgb r = F({a[i], b[i], d[i]});
    a[i] = r.r, b[i] = r.g, d[i] = r.b;
  }
}

}  // namespace

bool parse_color_space(std::string_view name, ColorSpace& out) {
  static constexpr struct {
    std::string_view name;
    ColorSpace space;
  } kNames[] = {{"rgb", ColorSpace::RGB}, {"hsv", ColorSpace::HSV}, {"hsl", ColorSpace::HSL},
                {"xyz", ColorSpace::XYZ}, {"xyy", ColorSpace::XYY}, {"yiq", ColorSpace::YIQ}};
  for (const auto& k : kNames) {
    bool same = name.size() == k.name.size() &&
                std::equal(name.begin(), name.end(), k.name.begin(), [](char a, char b) {
                  return std::tolower(static_cast<unsigned char>(a)) == b;
                });
    if (same) {
      out = k.space;
      return true;
    }
  }
  return false;
}

void to_rgb(ColorSpace from, float* const* c, size_t n) {
  switch (from) {
    case ColorSpace::RGB: return;
    case ColorSpace::HSV: return per_point<hsv_to_rgb>(c, n);
    case ColorSpace::HSL: return per_point<hsl_to_rgb>(c, n);
    case ColorSpace::XYZ: return apply(kFXyzToRgb, c, n);
    case ColorSpace::XYY: xyy_to_xyz(c, n); return apply(kFXyzToRgb, c, n);
    case ColorSpace::YIQ: return apply(kFYiqToRgb, c, n);
  }
}

void from_rgb(ColorSpace to, float* const* c, size_t n) {
  switch (to) {
    case ColorSpace::RGB: return;
    case ColorSpace::HSV: return per_point<rgb_to_hsv>(c, n);
    case ColorSpace::HSL: return per_point<rgb_to_hsl>(c, n);
    case ColorSpace::XYZ: return apply(kFRgbToXyz, c, n);
    case ColorSpace::XYY: apply(kFRgbToXyz, c, n); return xyz_to_xyy(c, n);
    case ColorSpace::YIQ: return apply(kFRgbToYiq, c, n);
  }
}

}  // namespace reyes::shadeops
