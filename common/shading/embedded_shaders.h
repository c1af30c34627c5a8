#pragma once
// The shipped shaders (shaders/*.sl: the RISpec standard shaders, defaultsurface, null),
// compiled into the binaries from their sources at build time (embed_shaders.cmake).
#include <string>
#include <vector>

namespace reyes {

struct EmbeddedShader {
  const char* name;    // "plastic"
  const char* source;  // the .sl text
};

const std::vector<EmbeddedShader>& embedded_shaders();

// The source of the shipped shader `name`, or null.
inline const char* embedded_shader(const std::string& name) {
  for (const EmbeddedShader& s : embedded_shaders())
    if (name == s.name) return s.source;
  return nullptr;
}

}  // namespace reyes
