#include "common/shading/spline.h"

#include <algorithm>
#include <cctype>

namespace reyes::shadeops {
namespace {

// A uniform cubic basis: the window of 4 knots P moves by `step` per segment, and on a
// segment at t in [0,1] the curve is [t^3 t^2 t 1] * m * P (the RISpec's basis matrices).
struct Basis {
  int step;
  float m[4][4];
};

constexpr Basis kBases[] = {
    // CatmullRom
    {1, {{-0.5f, 1.5f, -1.5f, 0.5f}, {1.0f, -2.5f, 2.0f, -0.5f}, {-0.5f, 0.0f, 0.5f, 0.0f}, {0.0f, 1.0f, 0.0f, 0.0f}}},
    // Bezier
    {3, {{-1.0f, 3.0f, -3.0f, 1.0f}, {3.0f, -6.0f, 3.0f, 0.0f}, {-3.0f, 3.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}}},
    // BSpline
    {1,
     {{-1.0f / 6, 3.0f / 6, -3.0f / 6, 1.0f / 6},
      {3.0f / 6, -6.0f / 6, 3.0f / 6, 0.0f},
      {-3.0f / 6, 0.0f, 3.0f / 6, 0.0f},
      {1.0f / 6, 4.0f / 6, 1.0f / 6, 0.0f}}},
    // Hermite: P = (value0, tangent0, value1, tangent1)
    {2, {{2.0f, 1.0f, -2.0f, 1.0f}, {-3.0f, -2.0f, 3.0f, -1.0f}, {0.0f, 1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}}},
    // Linear: P1 + t (P2 - P1)
    {1, {{0.0f, 0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f, 0.0f}, {0.0f, -1.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f, 0.0f}}},
};

const Basis& basis(SplineBasis b) {
  int i = static_cast<int>(b);
  return kBases[i >= 0 && i < 5 ? i : 0];
}

// Where value falls: the first knot of its segment's window and the position t on it.
struct Segment {
  int first;
  float t;
};
inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0
inline Segment locate(const Basis& b, float value, int nknots) {
  int segments = (nknots - 4) / b.step + 1;
  float u = clamp01(value) * static_cast<float>(segments);
  int s = std::min(static_cast<int>(u), segments - 1);
  return {s * b.step, u - static_cast<float>(s)};
}

inline float evaluate(const Basis& b, float t, float p0, float p1, float p2, float p3) {
  float c[4];
  for (int r = 0; r < 4; ++r) c[r] = b.m[r][0] * p0 + b.m[r][1] * p1 + b.m[r][2] * p2 + b.m[r][3] * p3;
  return ((c[0] * t + c[1]) * t + c[2]) * t + c[3];
}

}  // namespace

bool parse_spline_basis(std::string_view name, SplineBasis& out) {
  static constexpr struct {
    std::string_view name;
    SplineBasis basis;
  } kNames[] = {{"catmull-rom", SplineBasis::CatmullRom}, {"catmullrom", SplineBasis::CatmullRom},
                {"bezier", SplineBasis::Bezier},          {"bspline", SplineBasis::BSpline},
                {"b-spline", SplineBasis::BSpline},       {"hermite", SplineBasis::Hermite},
                {"linear", SplineBasis::Linear}};
  for (const auto& k : kNames) {
    bool same = name.size() == k.name.size() &&
                std::equal(name.begin(), name.end(), k.name.begin(), [](char a, char b) {
                  return std::tolower(static_cast<unsigned char>(a)) == b;
                });
    if (same) {
      out = k.basis;
      return true;
    }
  }
  return false;
}

int spline_min_knots(SplineBasis) { return 4; }

void spline(SplineBasis b, const float* value, const float* const* knots, int nknots, size_t n,
            float* out) {
  if (nknots < 4) {  // the compiler rejects these; stay in bounds anyway
    for (size_t i = 0; i < n; ++i) out[i] = nknots > 0 ? knots[0][i] : 0.0f;
    return;
  }
  const Basis& B = basis(b);
  if (nknots - 4 < B.step) {  // a single segment: the same 4 knots everywhere
    const float *k0 = knots[0], *k1 = knots[1], *k2 = knots[2], *k3 = knots[3];
    for (size_t i = 0; i < n; ++i)
      out[i] = evaluate(B, clamp01(value[i]), k0[i], k1[i], k2[i], k3[i]);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    Segment s = locate(B, value[i], nknots);
    const float* const* k = knots + s.first;
    out[i] = evaluate(B, s.t, k[0][i], k[1][i], k[2][i], k[3][i]);
  }
}

float spline_at(SplineBasis b, float value, const float* knots, int nknots) {
  if (nknots < 4) return nknots > 0 ? knots[0] : 0.0f;
  const Basis& B = basis(b);
  Segment s = locate(B, value, nknots);
  const float* k = knots + s.first;
  return evaluate(B, s.t, k[0], k[1], k[2], k[3]);
}

}  // namespace reyes::shadeops
