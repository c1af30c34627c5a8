// Whole-frame benchmarks over a few scenes, on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

std::shared_ptr<const Scene> load(const std::string& path) {
  Diagnostics diag;
  diag.set_quiet(true);
  auto r = load_rib_file(path, diag);
  if (!r.ok() || r.frames.empty()) return nullptr;
  return r.frames.back();
}

void BM_Frame(benchmark::State& state, const char* rel, bool shared) {
  std::string base = shared ? REYES_SHARED_SCENES_DIR : REYES_SCENES_DIR;
  auto scene = load(base + "/" + rel);
  if (!scene) {
    state.SkipWithError("scene not found");
    return;
  }
  RenderSettings settings;
  settings.threads = static_cast<int>(state.range(0));
  uint64_t mp = 0;
  for (auto _ : state) {
    FrameResult fr = render_frame(*scene, settings);
    mp = fr.stats.micropolygons_diced;
    benchmark::DoNotOptimize(fr.image.rgba().data());
  }
  state.counters["micropolygons"] = static_cast<double>(mp);
  state.counters["mp_per_s"] =
      benchmark::Counter(static_cast<double>(mp) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Frame, demo, "demo.rib", false)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, bike, "aqsis/archives/bike.rib", true)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, singlepolygon_transparent, "aqsis/objectinstance/singlepolygon.rib",
                  true)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, vase, "aqsis/vase/vase.rib", true)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace reyes
