#pragma once
// The standard light sources (RISpec Appendix A), evaluated over a whole grid at once.
#include <memory>
#include <string>
#include <vector>

#include "common/core/math.h"

namespace reyes {

struct ShaderInstance;

enum class LightKind { Ambient, Distant, Point, Spot };

// A light instance with its parameters resolved into camera space at LightSource time.
struct LightShader {
  LightKind kind = LightKind::Ambient;
  std::string name;
  Color color{1.0f};                            // intensity * lightcolor
  Vec3 from{0.0f};                              // camera space position
  Vec3 axis{0.0f, 0.0f, 1.0f};                  // normalized from -> to, camera space
  float cos_outside = 0.0f, cos_inside = 0.0f;  // spotlight cone
  float beam_distribution = 2.0f;
  // A light written in the shading language: runs on the VM (kind is then ignored).
  std::shared_ptr<const ShaderInstance> vm;
  std::vector<std::string> categories;  // __category, comma-separated in the RIB
  bool nondiffuse = false, nonspecular = false;
};

// Computes for every point of P (three arrays of n, or one point when not varying): L, from
// the surface towards the light (unnormalized, as a surface shader sees it), and Cl.
// Ambient lights have no direction (L = 0); callers treat them apart.
void illuminate(const LightShader& light, const float* const P[3], bool varying, int n,
                std::vector<float> (&L)[3], std::vector<float> (&Cl)[3]);

}  // namespace reyes
