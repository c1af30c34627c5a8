#pragma once
// Renders a whole frame on one machine: cuts the image into buckets and renders them in
// parallel on TBB; each tile is placed into the frame image.
#include <functional>
#include <optional>
#include <vector>

#include "common/image/frame_image.h"
#include "common/reyes/bucket_renderer.h"
#include "common/scene/scene.h"

namespace reyes {

class TextureLayer;

struct RenderSettings {
  int threads = 0;                 // 0: all cores
  std::optional<int> bucket_size;  // overrides Option "limits" "bucketsize"
  // Called after each bucket with (done, total), from worker threads, serialized.
  std::function<void(int, int)> progress;
  // Bytes of shaded grids kept for neighbouring buckets (0: no sharing); unset: the scene's
  // Option "limits" "gridmemory".
  std::optional<size_t> grid_cache_bytes;
  // Pieces' bounds and split decisions made once and shared by the buckets (false: every
  // bucket makes its own; the same bytes either way).
  bool share_splits = true;
  // Occlusion culling of pieces behind what a bucket already holds (false: none; the same
  // bytes either way).
  bool cull_hidden = true;
  // The frame's image keeps each pixel's depth even when no display writes it (tests).
  bool keep_depth = false;
  // The displays the frame will be written as, each named by its file's path: given, the
  // frame's image keeps only their pixels, in their files' own types
  // (FrameImage::for_displays); empty: its float pixels.
  std::vector<DisplaySpec> displays;
  // The texture layer of the process (one per render or worker); nullptr: render_frame makes
  // one for the frame.
  TextureLayer* textures = nullptr;
  // Run-time warnings (shaders, texture lookups), each once; nullptr: dropped.
  Diagnostics* warnings = nullptr;
  // Shaders' printf() lines (called from worker threads; each call is one whole line); empty:
  // dropped.
  std::function<void(const std::string&)> print;
};

struct FrameResult {
  FrameImage image;
  BucketStats stats;
  uint64_t grids_shaded_again = 0;  // grids shaded for more than one bucket
  // The most bytes of shaded grids kept at once, and the bytes of every grid shaded.
  uint64_t grid_cache_peak_bytes = 0, grid_bytes_shaded = 0;
  // Pieces a bucket found made by another, and the most pieces kept at once.
  uint64_t pieces_shared = 0, pieces_peak = 0;
  int buckets = 0;
  double seconds = 0;
};

// Buckets in row order over `image`, each at most bw x bh.
std::vector<PixelRect> make_buckets(const PixelRect& image, int bw, int bh);

FrameResult render_frame(const Scene& scene, const RenderSettings& settings);

}  // namespace reyes
