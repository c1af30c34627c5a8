#include "cli/render_command.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "cli/progress_bar.h"
#include "cli/stats_text.h"
#include "common/core/line_printer.h"
#include "common/image/image_compare.h"
#include "common/image/image_writer.h"
#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"
#include "common/sl/compile_cache.h"
#include "common/texture/texture_layer.h"

namespace reyes {

std::string output_path(const std::string& display_name, const std::string& override_path,
                        bool first_display, int frame, int frame_count) {
  std::string path = (first_display && !override_path.empty()) ? override_path : display_name;
  if (frame_count > 1 && first_display && !override_path.empty()) {
    std::filesystem::path p(path);
    char num[16];
    std::snprintf(num, sizeof num, ".%04d", frame);
    path = (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
  }
  return path;
}

namespace {

// Frames whose Displays a Make* request reads.
std::set<int> pass_frames(const BuildResult& built) {
  std::set<int> out;
  for (const PassMake& m : built.pass_makes)
    for (const auto& in : m.inputs) out.insert(in.first);
  return out;
}

// --stats for one frame: what it rendered, and what the texture cache read for it.
void print_frame_stats(const std::string& label, const FrameResult& fr, TextureLayer& textures) {
  RenderCounters c = fr.stats.counters();
  c.grids_shaded_again = static_cast<long long>(fr.grids_shaded_again);
  const TextureLayer::Stats t = textures.take_new_stats();
  c.texture_files = t.files, c.texture_bytes_read = t.bytes_read, c.texture_tiles = t.tiles;
  c.texture_lookups = t.lookups, c.texture_misses = t.misses;
  print_render_stats(stderr, label, "", fr.seconds, fr.buckets, c);
  print_texture_stats(stderr, label, c, t.memory_bytes);
}

// The Make* requests that wait for the frames rendered so far (a multi-pass scene), on the
// files those frames wrote; false after printing the error.
bool run_pass_makes(const BuildResult& built, int rendered,
                    const std::map<std::pair<int, std::string>, std::string>& written,
                    TextureLayer& textures) {
  for (const PassMake& m : built.pass_makes) {
    if (m.after_frames != rendered || !m.run) continue;
    std::vector<std::string> paths;
    for (const auto& in : m.inputs) {
      auto it = written.find(in);
      if (it == written.end()) {
        std::fprintf(stderr, "error: %s: %s: \"%s\" was not written by frame %d\n",
                     m.loc.str().c_str(), m.request.c_str(), in.second.c_str(), in.first + 1);
        return false;
      }
      paths.push_back(it->second);
    }
    if (std::string err = m.run(paths); !err.empty()) {
      std::fprintf(stderr, "error: %s: %s: %s\n", m.loc.str().c_str(), m.request.c_str(),
                   err.c_str());
      return false;
    }
    textures.invalidate(m.output);
  }
  return true;
}

}  // namespace

int run_render_command(const RenderCommandOptions& opt) {
  Diagnostics diag;
  if (!std::filesystem::is_regular_file(opt.scene)) {
    spdlog::error("{}: no such scene file", opt.scene);
    return 1;
  }
  BuildResult built = load_rib_file(opt.scene, diag, MakeFiles::Write,
                                    std::make_shared<sl::CompileCache>(opt.shader_cache));
  if (!built.ok()) {
    for (const auto& e : built.errors) std::fprintf(stderr, "error: %s\n", e.c_str());
    std::fprintf(stderr, "%s: render failed with %zu error(s)\n", opt.scene.c_str(),
                 built.errors.size());
    return 1;
  }
  if (built.frames.empty()) {
    std::fprintf(stderr, "%s: no frame to render (no WorldBegin/WorldEnd)\n", opt.scene.c_str());
    return 1;
  }
  const int frame_count = static_cast<int>(built.frames.size());
  TextureLayer textures(&diag);  // one texture cache for the whole render
  const auto print = stdout_printer();
  const std::set<int> passes = pass_frames(built);
  const int images = frame_count - static_cast<int>(passes.size());  // what -o names
  std::map<std::pair<int, std::string>, std::string> written;        // (frame, Display) -> file
  for (int index = 0; index < frame_count; ++index) {
    const auto& scene = built.frames[index];
    RenderSettings settings;
    settings.textures = &textures;
    settings.warnings = &diag;  // shaders' run-time warnings, once each
    settings.print = print;     // shaders' printf()
    settings.threads = opt.threads;
    settings.bucket_size = opt.bucket_size;
    std::string label = "frame " + std::to_string(scene->options.frame_number);
    ProgressBar bar(stderr, label, opt.progress && stream_is_terminal(stderr));
    settings.progress = [&bar](int done, int total) { bar.update(done, total); };
    // The frame keeps only what its displays write, each named by the file it is written to
    // (-o names the image, not a pass that a later Make* request reads).
    const std::vector<DisplaySpec> displays =
        displays_or_default(scene->options, std::filesystem::path(opt.scene).stem().string());
    settings.displays = displays;
    for (size_t i = 0; i < displays.size(); ++i)
      settings.displays[i].name =
          output_path(displays[i].name, passes.count(index) ? "" : opt.output, i == 0,
                      scene->options.frame_number, images);
    FrameResult fr;
    try {
      if (!opt.overrides.empty()) {
        Scene changed = *scene;
        apply_overrides(changed, opt.overrides);
        fr = render_frame(changed, settings);
      } else {
        fr = render_frame(*scene, settings);
      }
    } catch (const std::exception& e) {
      bar.finish();
      std::fprintf(stderr, "error: %s: %s\n", opt.scene.c_str(), e.what());
      return 1;
    }
    bar.finish();
    for (size_t i = 0; i < displays.size(); ++i) {
      try {
        write_display(fr.image, i, displays[i], scene->options, settings.displays[i].name);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
      }
      written[{index, displays[i].name}] = settings.displays[i].name;
    }
    if (!run_pass_makes(built, index + 1, written, textures)) return 1;
    if (opt.stats) print_frame_stats(label, fr, textures);
    for (const std::string& w : stats_warnings(*scene, fr.stats)) diag.warn(label + ": " + w);
  }
  return 0;
}

int run_compare_command(const std::string& image, const std::string& reference, double epsilon,
                        bool json) {
  try {
    ImageError e = compare_image_files(image, reference, epsilon);
    if (json) {
      // JSON has no infinity: identical images give "psnr": null.
      std::string psnr = std::isfinite(e.psnr) ? std::to_string(e.psnr) : "null";
      std::printf("{\"rmse\": %.9g, \"relmse\": %.9g, \"psnr\": %s, \"values\": %zu}\n", e.rmse,
                  e.relmse, psnr.c_str(), e.values);
    } else
      std::printf("RMSE %.6g  relMSE %.6g  PSNR %.2f dB  (%zu values)\n", e.rmse, e.relmse, e.psnr,
                  e.values);
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "error: %s\n", ex.what());
    return 1;
  }
}

}  // namespace reyes
