#pragma once
// Memory that shading reuses from grid to grid on one thread (one bucket at a time): the
// lights' results and the VM's register arenas. Owned by the bucket renderer and handed
// down through ShadeContext, so no grid allocates and zeroes its registers afresh.
#include <vector>

#include "common/shading/grid_lights.h"

namespace reyes {

struct ShadingScratch {
  GridLights lights{{}};
  std::vector<float> soa;  // grid values converted for the lights

  // A register arena for one ShaderRun of the current grid.
  std::vector<float>* arena() {
    if (next_ == arenas_.size()) arenas_.emplace_back();
    return &arenas_[next_++];
  }
  void begin_grid() { next_ = 0; }

 private:
  std::vector<std::vector<float>> arenas_;
  size_t next_ = 0;
};

}  // namespace reyes
