#include "common/scene/overrides.h"

#include <map>
#include <string>

#include "common/core/diagnostics.h"

namespace reyes {

void apply_overrides(Scene& scene, const SceneOverrides& o) {
  if (o.pixel_samples) {
    const int n = *o.pixel_samples, lim = scene.options.limits.max_pixel_samples;
    if (n < 1 || n > lim)
      throw LimitError("--pixel-samples " + std::to_string(n) + " is outside 1..limit " +
                       "\"pixelsamples\" (" + std::to_string(lim) + ")");
    scene.options.xsamples = scene.options.ysamples = n;
  }
  if (o.shading_rate) {
    if (!(*o.shading_rate > 0.0f)) throw LimitError("--shading-rate must be positive");
    // Primitives share attribute blocks: give each distinct block one modified copy.
    std::map<const Attributes*, std::shared_ptr<const Attributes>> copies;
    for (ScenePrimitive& p : scene.primitives) {
      auto& c = copies[p.attrs.get()];
      if (!c) {
        auto a = std::make_shared<Attributes>(*p.attrs);
        a->shading_rate = *o.shading_rate;
        c = std::move(a);
      }
      p.attrs = c;
    }
  }
}

}  // namespace reyes
