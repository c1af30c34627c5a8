#include "coordinator/scene_analysis.h"

#include "common/bundle/bundle_packer.h"
#include "common/rib/scene_loader.h"

namespace reyes {

SceneAnalysis analyze_bundle(const Manifest& manifest, const BlobStore& blobs,
                             const std::filesystem::path& work_dir) {
  SceneAnalysis out;
  std::string err;
  if (!materialize_bundle(manifest, blobs, work_dir, &err)) {
    out.error = err;
    out.unpacked = false;
    return out;
  }
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult built = load_rib_file(work_dir / manifest.scene, diag);
  if (!built.ok()) {
    for (const auto& e : built.errors) {
      // Locations name the file inside the bundle, not the coordinator's folder.
      std::string m = e;
      std::string prefix = (work_dir / "").string();
      if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
      out.error += (out.error.empty() ? "" : "\n") + m;
    }
    return out;
  }
  for (const auto& scene : built.frames) {
    FrameSpec f;
    f.number = scene->options.frame_number;
    f.image = scene->camera.image_rect();
    f.bucket_w = scene->options.limits.bucket_w;
    f.bucket_h = scene->options.limits.bucket_h;
    f.options = scene->options;
    out.frames.push_back(std::move(f));
  }
  return out;
}

}  // namespace reyes
