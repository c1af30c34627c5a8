// What a scene does not need, it does not pay for: each pair renders the same scene with
// and without a feature in use, so the ratio shows the saving (compare within one run).
//   static vs moving (time samples), pinhole vs depth of field (lens samples),
//   opaque vs transparent (fragment lists), Shutter closed vs open on a static scene.
#include <benchmark/benchmark.h>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

std::string scene(const std::string& options, const std::string& object_prefix) {
  return "Format 320 240 1\nPixelSamples 4 4\nProjection \"perspective\" \"fov\" 40\n" + options +
         "Translate 0 0 6\nWorldBegin\nLightSource \"distantlight\" 1 \"from\" [-1 2 -3] \"to\" [0 "
         "0 0]\n"
         "Surface \"plastic\"\n" +
         object_prefix +
         "Sphere 1 -1 1 360\nTranslate 1.5 0 1\nCylinder 0.5 -1 1 360\n"
         "Polygon \"P\" [-4 -1 -2  4 -1 -2  4 -1 6  -4 -1 6]\nWorldEnd\n";
}

void BM_Variant(benchmark::State& state, const char* options, const char* prefix) {
  Diagnostics diag;
  diag.set_quiet(true);
  auto built = load_rib_text(scene(options, prefix), "bench.rib", ".", diag);
  if (!built.ok()) {
    state.SkipWithError(built.errors[0].c_str());
    return;
  }
  RenderSettings settings;
  settings.threads = 1;
  for (auto _ : state) {
    FrameResult fr = render_frame(*built.frames[0], settings);
    benchmark::DoNotOptimize(fr.image.rgba().data());
  }
}

BENCHMARK_CAPTURE(BM_Variant, static_shutter_closed, "", "")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Variant, static_shutter_open, "Shutter 0 1\n", "")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Variant, moving, "Shutter 0 1\n",
                  "MotionBegin [0 1]\nTranslate 0 0 0\nTranslate 0.3 0 0\nMotionEnd\n")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Variant, depth_of_field, "DepthOfField 8 0.3 6\n", "")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Variant, transparent, "", "Opacity 0.6 0.6 0.6\n")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace reyes
