#pragma once
// Shading stage: runs the primitive's surface shader over a diced grid with its lights,
// then projects the grid to raster space for sampling.
#include "common/reyes/grid.h"
#include "common/scene/scene.h"

namespace reyes {

void shade_grid(const Scene& scene, const Attributes& attrs, Grid& grid);
void project_grid(const Camera& camera, Grid& grid);

}  // namespace reyes
