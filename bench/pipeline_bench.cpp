// Micro-benchmarks of the per-grid pipeline stages: dice, shade, sample. Throughput is
// reported in micropolygons per second on one core (items_per_second).
#include <benchmark/benchmark.h>

#include "common/reyes/dice.h"
#include "common/reyes/sample_buffer.h"
#include "common/reyes/shade.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

std::shared_ptr<const Scene> sphere_scene(const char* surface) {
  std::string rib =
      std::string(
          "Format 256 256 1\nPixelSamples 4 4\nProjection \"perspective\" \"fov\" 30\n"
          "WorldBegin\nLightSource \"ambientlight\" 1 \"intensity\" 0.1\n"
          "LightSource \"distantlight\" 2 \"from\" [1 1 -1] \"to\" [0 0 0]\n"
          "LightSource \"pointlight\" 3 \"from\" [-2 2 -2] \"intensity\" 8\nSurface \"") +
      surface + "\"\nTranslate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n";
  Diagnostics diag;
  diag.set_quiet(true);
  auto r = load_rib_text(rib, "bench.rib", ".", diag);
  return r.frames.at(0);
}

void BM_Dice(benchmark::State& state) {
  auto scene = sphere_scene("plastic");
  Piece piece{&scene->primitives[0], ParamRange{0.1, 0.2, 0.4, 0.5}, 0};
  const int n = static_cast<int>(state.range(0));
  Grid g;
  for (auto _ : state) {
    dice(piece, n, n, g);
    benchmark::DoNotOptimize(g.P.data());
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}
BENCHMARK(BM_Dice)->Arg(8)->Arg(16)->Arg(32);

void BM_Shade(benchmark::State& state, const char* surface) {
  auto scene = sphere_scene(surface);
  Piece piece{&scene->primitives[0], ParamRange{0.1, 0.2, 0.4, 0.5}, 0};
  Grid g;
  dice(piece, 16, 16, g);
  for (auto _ : state) {
    shade_grid(*scene, piece, 1u, g);
    benchmark::DoNotOptimize(g.Ci.data());
  }
  state.SetItemsProcessed(state.iterations() * 16 * 16);
}
BENCHMARK_CAPTURE(BM_Shade, plastic, "plastic");
BENCHMARK_CAPTURE(BM_Shade, matte, "matte");
BENCHMARK_CAPTURE(BM_Shade, constant, "constant");

// Samples a grid of 16x16 one-pixel micropolygons into a 16x16-pixel bucket.
void BM_Sample(benchmark::State& state) {
  const bool fragments = state.range(0) != 0;
  auto scene = sphere_scene("plastic");
  Grid g;
  Piece piece{&scene->primitives[0], ParamRange{0.2, 0.3, 0.45, 0.55}, 0};
  dice(piece, 16, 16, g);
  shade_grid(*scene, piece, 1u, g);
  project_grid(scene->camera, g);
  // Centre the region on the grid.
  float cx = 0, cy = 0;
  for (const Vec3& r : g.raster) cx += r.x, cy += r.y;
  cx /= g.raster.size();
  cy /= g.raster.size();
  PixelRect region{int(cx) - 12, int(cy) - 12, int(cx) + 12, int(cy) + 12};
  SampleLayout layout{region, 4, 4};
  SampleBuffer::InsertOptions io;
  for (auto _ : state) {
    SampleBuffer sb(layout, true, 1, fragments, Limits{});
    sb.insert(g, io);
    sb.resolve();
    benchmark::DoNotOptimize(sb.color(0));
  }
  state.SetItemsProcessed(state.iterations() * 16 * 16);
}
BENCHMARK(BM_Sample)->Arg(0)->Arg(1)->ArgName("abuffer");

// The whole per-grid pipeline, as the bucket renderer runs it.
void BM_DiceShadeSample(benchmark::State& state) {
  auto scene = sphere_scene("plastic");
  Piece piece{&scene->primitives[0], ParamRange{0.2, 0.3, 0.45, 0.55}, 0};
  Grid g;
  dice(piece, 16, 16, g);
  project_grid(scene->camera, g);
  float cx = 0, cy = 0;
  for (const Vec3& r : g.raster) cx += r.x, cy += r.y;
  cx /= g.raster.size();
  cy /= g.raster.size();
  SampleLayout layout{PixelRect{int(cx) - 12, int(cy) - 12, int(cx) + 12, int(cy) + 12}, 4, 4};
  SampleBuffer sb(layout, true, 1, false, Limits{});
  SampleBuffer::InsertOptions io;
  for (auto _ : state) {
    dice(piece, 16, 16, g);
    shade_grid(*scene, piece, 1u, g);
    project_grid(scene->camera, g);
    sb.insert(g, io);
  }
  state.SetItemsProcessed(state.iterations() * 16 * 16);
}
BENCHMARK(BM_DiceShadeSample);

}  // namespace
}  // namespace reyes
