#include "common/reyes/frame_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>

#include "common/core/tsan.h"
#include "common/reyes/frame_caches.h"
#include "common/texture/texture_layer.h"

namespace reyes {

std::vector<PixelRect> make_buckets(const PixelRect& image, int bw, int bh) {
  std::vector<PixelRect> out;
  for (int y = image.y0; y < image.y1; y += bh)
    for (int x = image.x0; x < image.x1; x += bw)
      out.push_back({x, y, std::min(x + bw, image.x1), std::min(y + bh, image.y1)});
  return out;
}

// The image the frame's tiles are placed into: its displays' encodings, or its float pixels.
static FrameImage frame_image(const Scene& scene, const RenderSettings& settings) {
  const PixelRect rect = scene.camera.image_rect();
  const int aov_floats = scene.options.aov_floats();
  if (!settings.displays.empty())
    return FrameImage::for_displays(rect, aov_floats, settings.displays, scene.options);
  const auto& displays = scene.options.displays;
  return FrameImage(rect, aov_floats, wants_deep(displays),
                    settings.keep_depth || wants_depth(displays));
}

FrameResult render_frame(const Scene& scene, const RenderSettings& settings) {
  auto t0 = std::chrono::steady_clock::now();
  const Limits& L = scene.options.limits;
  int bw = settings.bucket_size.value_or(L.bucket_w),
      bh = settings.bucket_size.value_or(L.bucket_h);
  FrameResult result;
  result.image = frame_image(scene, settings);
  std::vector<PixelRect> buckets = make_buckets(scene.camera.image_rect(), bw, bh);
  result.buckets = static_cast<int>(buckets.size());
  FrameSetup setup(scene);
  std::unique_ptr<TextureLayer> own_textures;
  TextureLayer* textures = settings.textures;
  if (!textures) textures = (own_textures = std::make_unique<TextureLayer>()).get();
  textures->set_memory_limit_mib(L.texture_memory_mib);
  FrameCaches caches(scene, bw, bh, settings.grid_cache_bytes);
  GridCache* cache = caches.grids.get();
  std::mutex mu;
  std::atomic<int> done{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  // The hand-off to and from TBB's threads, told to ThreadSanitizer (TBB's is in its .so).
  tsan_release(&buckets);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, buckets.size(), 1), [&](const auto& r) {
      tsan_acquire(&buckets);
      for (size_t i = r.begin(); i != r.end(); ++i) {
        {
          std::lock_guard lock(mu);
          if (failure) return;
        }
        try {
          BucketContext ctx;
          ctx.grids = cache;
          ctx.splits = settings.share_splits ? &caches.splits : nullptr;
          ctx.cull_hidden = settings.cull_hidden;
          ctx.cancelled = &failed;
          ctx.textures = textures;
          ctx.warnings = settings.warnings;
          ctx.print = settings.print ? &settings.print : nullptr;
          Tile tile = render_bucket(scene, setup, buckets[i], ctx);
          std::lock_guard lock(mu);
          result.image.place(std::move(tile));
          result.stats.add(ctx.stats);
          int d = ++done;
          if (settings.progress) settings.progress(d, result.buckets);
        } catch (...) {
          std::lock_guard lock(mu);
          if (!failure) failure = std::current_exception();
          failed = true;
        }
      }
      tsan_release(&result);
    });
  });
  tsan_acquire(&result);
  if (failure) std::rethrow_exception(failure);
  result.pieces_shared = caches.splits.hits();
  result.pieces_peak = caches.splits.peak_entries();
  if (cache) {
    result.grids_shaded_again = cache->shaded_again();
    result.grid_cache_peak_bytes = cache->peak_bytes();
    result.grid_bytes_shaded = cache->shaded_bytes();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace reyes
