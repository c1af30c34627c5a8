#include "common/shading/illuminance.h"

#include <algorithm>

namespace reyes {

void illuminance(const std::vector<const LightShader*>& lights, const std::vector<Vec3>& P,
                 const std::vector<Vec3>& Nf, const std::vector<Vec3>& V, float roughness,
                 bool want_diffuse, bool want_specular, LightingResult& out) {
  const size_t n = P.size();
  out.ambient.assign(n, Color(0.0f));
  out.diffuse.assign(want_diffuse ? n : 0, Color(0.0f));
  out.specular.assign(want_specular ? n : 0, Color(0.0f));
  // Exponent 1/(roughness/8), as PRMan, BMRT, Aqsis and Pixie use (the spec says 1/roughness).
  const float inv_rough = roughness > 0.0f ? 8.0f / roughness : 1e6f;
  std::vector<Vec3> L;
  std::vector<Color> Cl;
  for (const LightShader* light : lights) {
    illuminate(*light, P, L, Cl);
    if (light->kind == LightKind::Ambient) {
      for (size_t i = 0; i < n; ++i) out.ambient[i] += Cl[i];
      continue;
    }
    if (!want_diffuse && !want_specular) continue;
    for (size_t i = 0; i < n; ++i) {
      float len = glm::length(L[i]);
      if (len <= 0.0f) continue;
      Vec3 Ln = L[i] / len;
      float ndotl = glm::dot(Nf[i], Ln);
      if (ndotl <= 0.0f) continue;  // illuminance cone: the hemisphere around Nf
      if (want_diffuse) out.diffuse[i] += Cl[i] * ndotl;
      if (want_specular) {
        Vec3 H = Ln + V[i];
        float hl = glm::length(H);
        if (hl <= 0.0f) continue;
        float ndoth = std::max(0.0f, glm::dot(Nf[i], H / hl));
        out.specular[i] += Cl[i] * std::pow(ndoth, inv_rough);
      }
    }
  }
}

}  // namespace reyes
