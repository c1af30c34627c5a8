#include "common/shading/light.h"

#include <algorithm>
#include <cmath>

namespace reyes {

namespace {

float smoothstep(float e0, float e1, float x) {
  if (x <= e0) return 0.0f;
  if (x >= e1) return 1.0f;
  float t = (x - e0) / (e1 - e0);
  return t * t * (3.0f - 2.0f * t);
}

void fill(std::vector<float> (&v)[3], int n, const Vec3& x) {
  for (int c = 0; c < 3; ++c) v[c].assign(n, x[c]);
}

// Point and spot lights: L = from - P; Cl falls off with the square of the distance (and,
// for a spot, with the cone and the beam).
void positional(const LightShader& light, const float* const P[3], bool varying, int n,
                std::vector<float> (&L)[3], std::vector<float> (&Cl)[3]) {
  const bool spot = light.kind == LightKind::Spot;
  for (int k = 0; k < n; ++k) {
    const int s = varying ? k : 0;
    const Vec3 d = light.from - Vec3(P[0][s], P[1][s], P[2][s]);
    const float d2 = glm::dot(d, d);
    for (int c = 0; c < 3; ++c) L[c][k] = d[c];
    float atten = d2 > 0.0f ? 1.0f / d2 : 0.0f;
    if (spot && d2 > 0.0f) {
      const float cosangle = -glm::dot(d, light.axis) / std::sqrt(d2);  // axis vs light->P
      atten = cosangle <= light.cos_outside
                  ? 0.0f
                  : atten * std::pow(std::max(cosangle, 0.0f), light.beam_distribution) *
                        smoothstep(light.cos_outside, light.cos_inside, cosangle);
    }
    for (int c = 0; c < 3; ++c) Cl[c][k] = light.color[c] * atten;
  }
}

}  // namespace

void illuminate(const LightShader& light, const float* const P[3], bool varying, int n,
                std::vector<float> (&L)[3], std::vector<float> (&Cl)[3]) {
  for (int c = 0; c < 3; ++c) L[c].resize(n), Cl[c].resize(n);
  switch (light.kind) {
    case LightKind::Ambient:
      fill(L, n, Vec3(0.0f));
      fill(Cl, n, light.color);
      break;
    case LightKind::Distant:
      // solar(to - from, 0): light arrives along the axis; L points back toward the light.
      fill(L, n, -light.axis);
      fill(Cl, n, light.color);
      break;
    case LightKind::Point:
    case LightKind::Spot: positional(light, P, varying, n, L, Cl); break;
  }
}

}  // namespace reyes
