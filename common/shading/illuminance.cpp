#include "common/shading/illuminance.h"

#include <algorithm>
#include <cmath>

namespace reyes {

void illuminance(const std::vector<LightResult>& lights, const std::vector<Vec3>& Nf,
                 const std::vector<Vec3>& V, float roughness, bool want_diffuse, bool want_specular,
                 LightingResult& out) {
  const size_t n = Nf.size();
  out.ambient.assign(n, Color(0.0f));
  out.diffuse.assign(want_diffuse ? n : 0, Color(0.0f));
  out.specular.assign(want_specular ? n : 0, Color(0.0f));
  const float inv_rough = roughness > 0.0f ? 8.0f / roughness : 1e6f;
  for (const LightResult& light : lights) {
    if (light.ambient) {
      for (size_t i = 0; i < n; ++i) out.ambient[i] += Color(light.Cl[0][i], light.Cl[1][i], light.Cl[2][i]);
      continue;
    }
    const bool diff = want_diffuse && !light.nondiffuse, spec = want_specular && !light.nonspecular;
    if (!diff && !spec) continue;
    for (size_t i = 0; i < n; ++i) {
      const Vec3 L(light.L[0][i], light.L[1][i], light.L[2][i]);
      const float len = glm::length(L);
      if (len <= 0.0f) continue;
      const Vec3 Ln = L / len;
      const float ndotl = glm::dot(Nf[i], Ln);
      if (ndotl <= 0.0f) continue;  // illuminance cone: the hemisphere around Nf
      const Color Cl(light.Cl[0][i], light.Cl[1][i], light.Cl[2][i]);
      if (diff) out.diffuse[i] += Cl * ndotl;
      if (spec) {
        const Vec3 H = Ln + V[i];
        const float hl = glm::length(H);
        if (hl <= 0.0f) continue;
        const float ndoth = std::max(0.0f, glm::dot(Nf[i], H / hl));
        out.specular[i] += Cl * std::pow(ndoth, inv_rough);
      }
    }
  }
}

}  // namespace reyes
