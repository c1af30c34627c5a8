#pragma once
// Shading-language shaders as the pipeline calls them: a surface shader (SurfaceShader)
// and displacement, both running a ShaderInstance on the VM over a grid.
#include <memory>

#include "common/shading/shader_instance.h"
#include "common/image/tile.h"
#include "common/shading/surface_shader.h"

namespace reyes {

std::shared_ptr<const SurfaceShader> make_vm_surface(std::shared_ptr<const ShaderInstance> inst);

// Runs a displacement shader over the grid: moves P and sets N (recomputed by the shader).
void run_displacement(const ShaderInstance& inst, Grid& g, const ShadeContext& ctx);

// Runs an atmosphere (volume) shader on a shaded grid: changes Ci and Oi between the
// surface and the eye.
void run_atmosphere(const ShaderInstance& inst, Grid& g, const ShadeContext& ctx);

// Runs an imager shader on a tile's final pixels (before exposure and quantization): P is
// the pixel centre in raster space, Ci the colour, alpha and Oi the coverage.
void run_imager(const ShaderInstance& inst, Tile& tile, const ShadeContext& ctx);

}  // namespace reyes
