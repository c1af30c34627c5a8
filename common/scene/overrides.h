#pragma once
// Settings a user imposes on a scene from the command line, over what the RIB says: the
// sampling and shading-rate sweeps of the error-against-time study use them.
#include <optional>

#include "common/scene/scene.h"

namespace reyes {

struct SceneOverrides {
  std::optional<int> pixel_samples;   // PixelSamples n n
  std::optional<float> shading_rate;  // ShadingRate of every primitive
  bool empty() const { return !pixel_samples && !shading_rate; }
};

// Applies the overrides; throws LimitError where one exceeds the scene's limits.
void apply_overrides(Scene& scene, const SceneOverrides& o);

}  // namespace reyes
