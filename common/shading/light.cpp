#include "common/shading/light.h"

#include <algorithm>

namespace reyes {

namespace {
float smoothstep(float e0, float e1, float x) {
  if (x <= e0) return 0.0f;
  if (x >= e1) return 1.0f;
  float t = (x - e0) / (e1 - e0);
  return t * t * (3.0f - 2.0f * t);
}
}  // namespace

void illuminate(const LightShader& light, const std::vector<Vec3>& P, std::vector<Vec3>& L,
                std::vector<Color>& Cl) {
  const size_t n = P.size();
  L.resize(n);
  Cl.resize(n);
  switch (light.kind) {
    case LightKind::Ambient:
      for (size_t i = 0; i < n; ++i) {
        L[i] = Vec3(0.0f);
        Cl[i] = light.color;
      }
      break;
    case LightKind::Distant:
      // solar(to - from, 0): light arrives along the axis; L points back toward the light.
      for (size_t i = 0; i < n; ++i) {
        L[i] = -light.axis;
        Cl[i] = light.color;
      }
      break;
    case LightKind::Point:
      for (size_t i = 0; i < n; ++i) {
        Vec3 d = light.from - P[i];
        float d2 = glm::dot(d, d);
        L[i] = d;
        Cl[i] = d2 > 0.0f ? light.color / d2 : Color(0.0f);
      }
      break;
    case LightKind::Spot:
      for (size_t i = 0; i < n; ++i) {
        Vec3 d = light.from - P[i];
        float d2 = glm::dot(d, d);
        L[i] = d;
        if (d2 <= 0.0f) {
          Cl[i] = Color(0.0f);
          continue;
        }
        float inv = 1.0f / std::sqrt(d2);
        float cosangle = -glm::dot(d, light.axis) * inv;  // angle between axis and light->P
        if (cosangle <= light.cos_outside) {
          Cl[i] = Color(0.0f);
          continue;
        }
        float atten = std::pow(std::max(cosangle, 0.0f), light.beam_distribution) / d2;
        atten *= smoothstep(light.cos_outside, light.cos_inside, cosangle);
        Cl[i] = light.color * atten;
      }
      break;
  }
}

}  // namespace reyes
