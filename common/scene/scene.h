#pragma once
// One frame's immutable scene: options, camera, lights and primitives. Built by the scene
// builder from RIB; read (never written) by the pipeline, from any number of threads.
#include <memory>
#include <vector>

#include "common/geometry/shape.h"
#include "common/scene/attributes.h"
#include "common/scene/camera.h"
#include "common/scene/options.h"
#include "common/scene/solids.h"
#include "common/shading/light.h"
#include "common/shading/shading_env.h"

namespace reyes {

struct ScenePrimitive {
  std::shared_ptr<const Shape> shape;  // at shutter open (the first time key)
  // Motion: the same shape at each time key (keys[0] == shape); empty when it does not move.
  std::vector<std::shared_ptr<const Shape>> keys;
  std::vector<float> times;
  bool moves() const { return keys.size() > 1; }
  SourceLoc loc;  // where the scene made it, for error messages
  // The transform it was made with ("object" space), shared by the primitives one request
  // made (a patch mesh's thousands of patches: 128 bytes each otherwise); null: the identity.
  std::shared_ptr<const Mat4> camera_from_object;
  const Mat4& object_to_camera() const {
    static const Mat4 kIdentity{1.0};
    return camera_from_object ? *camera_from_object : kIdentity;
  }
  std::shared_ptr<const Attributes> attrs;
  // Whether any sample of this primitive can be less than fully opaque (A-buffer needed).
  bool maybe_transparent = false;
};

struct Scene {
  Options options;
  Camera camera;
  SpaceSet spaces;  // world and CoordinateSystem spaces, for the shading language
  std::shared_ptr<const ShaderInstance> imager;  // Imager: runs on each tile's final pixels
  std::vector<LightShader> lights;
  std::vector<ScenePrimitive> primitives;
  std::shared_ptr<const SolidTable> solids;  // SolidBegin blocks; null when there are none
  std::string source;                        // the RIB file the frame came from
};

}  // namespace reyes
