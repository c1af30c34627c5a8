#pragma once
// A light source of the scene: a shading-language light shader bound at its LightSource
// request (run per grid by GridLights), with the categories surfaces select it by.
#include <memory>
#include <string>
#include <vector>

namespace reyes {

struct ShaderInstance;

struct LightShader {
  std::string name;
  std::shared_ptr<const ShaderInstance> vm;
  std::vector<std::string> categories;  // __category, comma-separated in the RIB
  bool nondiffuse = false, nonspecular = false;
};

}  // namespace reyes
