#pragma once
// Renders one bucket from the scene alone: bound -> split -> dice -> shade -> sample ->
// resolve. No I/O and no globals; the same inputs give the same tile on any machine.
#include <atomic>
#include <cstdint>

#include "common/core/diagnostics.h"
#include "common/image/tile.h"
#include "common/reyes/frame_setup.h"
#include "common/reyes/grid_cache.h"
#include "common/scene/scene.h"

namespace reyes {

struct BucketStats {
  uint64_t pieces = 0, splits = 0, grids = 0, micropolygons_diced = 0;
  uint64_t micropolygons_sampled = 0, sample_hits = 0, fragments_dropped = 0;
  uint64_t eye_culled = 0, depth_clamped = 0;
  uint64_t grids_shaded_again = 0;  // shaded here although a neighbour bucket had shaded it
  bool used_fragments = false;
  void add(const BucketStats& o);
};

struct BucketContext {
  BucketStats stats;
  // Grids shared with neighbouring buckets; optional (nullptr: dice everything here).
  GridCache* grids = nullptr;
  // Set by the caller to stop early (another bucket of the frame failed); optional.
  const std::atomic<bool>* cancelled = nullptr;
};

Tile render_bucket(const Scene& scene, const FrameSetup& setup, const PixelRect& bucket,
                   BucketContext& ctx);

}  // namespace reyes
