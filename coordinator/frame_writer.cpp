#include "coordinator/frame_writer.h"

#include <map>
#include <optional>
#include <stdexcept>

#include "common/bundle/blob_store.h"
#include "common/image/image_writer.h"
#include "common/image/tile_codec.h"

namespace reyes {

std::filesystem::path output_dir(const std::filesystem::path& data_dir, const std::string& job) {
  return data_dir / "outputs" / job;
}

static std::vector<DisplaySpec> displays_of(const FrameSpec& f, const std::string& stem) {
  return displays_or_default(f.options, stem);
}

std::vector<std::string> display_paths(const FrameSpec& f, const std::string& stem) {
  std::vector<std::string> out;
  for (const auto& d : displays_of(f, stem)) out.push_back(d.name);
  return out;
}

std::vector<std::vector<std::string>> output_names(const std::vector<FrameRec>& frames,
                                                   const std::string& stem) {
  std::map<std::string, int> uses;
  for (const auto& f : frames)
    for (const auto& d : displays_of(f.spec, stem))
      ++uses[std::filesystem::path(d.name).filename().string()];
  std::vector<std::vector<std::string>> out;
  for (const auto& f : frames) {
    std::vector<std::string> names;
    for (const auto& d : displays_of(f.spec, stem)) {
      std::filesystem::path p = std::filesystem::path(d.name).filename();
      std::string name = p.string();
      if (name.empty() || name == "." || name == "..") name = stem + ".tif";
      if (uses[name] > 1) {
        char num[16];
        std::snprintf(num, sizeof num, ".%04d", f.spec.number);
        name = p.stem().string() + num + p.extension().string();
      }
      names.push_back(name);
    }
    out.push_back(std::move(names));
  }
  return out;
}

FrameImage frame_image_for(const FrameSpec& f) {
  // The output names keep each display's extension (output_names), so a display's name picks
  // the format its file is written in; the default display's is ".tif" whatever the stem.
  return FrameImage::for_displays(f.image, display_aov_floats(f.options.displays),
                                  displays_of(f, "frame"), f.options);
}

// Every tile of the frame, read back from the store.
static FrameImage assemble_frame(const TileStore& tiles, const JobRec& job, int frame) {
  const FrameRec& fr = job.frames.at(frame);
  FrameImage image = frame_image_for(fr.spec);
  for (size_t k = 0; k < fr.buckets.size(); ++k) {
    const BucketRec& b = fr.buckets[k];
    auto bytes = tiles.get({job.id, frame, static_cast<int>(k), b.tile_digest});
    if (!bytes) throw std::runtime_error("tile of bucket " + std::to_string(k) + " is missing");
    std::string err;
    auto tile = decode_tile(*bytes, size_t(b.rect.width()) * b.rect.height(), &err);
    if (!tile || !(tile->rect == b.rect))
      throw std::runtime_error("tile of bucket " + std::to_string(k) + ": " + err);
    image.place(std::move(*tile));
  }
  return image;
}

std::vector<std::string> write_frame(const std::filesystem::path& data_dir, const TileStore& tiles,
                                     const JobRec& job, int frame) {
  const FrameRec& fr = job.frames.at(frame);
  // In memory the tiles are already placed; files are read back.
  std::optional<FrameImage> assembled;
  const FrameImage* image = tiles.frame_image(job.id, frame);
  if (!image) image = &assembled.emplace(assemble_frame(tiles, job, frame));
  std::string stem = std::filesystem::path(job.manifest.scene).stem().string();
  auto names = output_names(job.frames, stem)[frame];
  auto displays = displays_of(fr.spec, stem);
  std::filesystem::path dir = output_dir(data_dir, job.id);
  std::filesystem::create_directories(dir);
  for (size_t i = 0; i < displays.size(); ++i) {
    std::filesystem::path tmp = dir / (".partial-" + names[i]);
    // Write through OpenImageIO to a temporary name, then rename: readers never see half a file.
    write_display(*image, i, displays[i], fr.spec.options, tmp.string());
    std::filesystem::rename(tmp, dir / names[i]);
  }
  return names;
}

}  // namespace reyes
