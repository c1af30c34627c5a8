#include "coordinator/tile_store.h"

#include <system_error>

#include "common/bundle/blob_store.h"

namespace reyes {

TileStore::TileStore(std::filesystem::path data_dir, Kind kind, bool fsync)
    : data_dir_(std::move(data_dir)), kind_(kind), fsync_(fsync) {}

std::filesystem::path TileStore::file_path(const std::filesystem::path& data_dir,
                                           const TileKey& key) {
  return data_dir / "tiles" / key.job / std::to_string(key.frame) /
         (std::to_string(key.bucket) + "-" + key.digest.substr(0, 16) + ".tile");
}

bool TileStore::put(const TileKey& key, const std::string& bytes, int* error_number) {
  if (kind_ == Kind::Memory) return true;
  return has(key) || write_file_durably(file_path(data_dir_, key), bytes, fsync_, error_number);
}

bool TileStore::has(const TileKey& key) const {
  if (kind_ == Kind::Memory) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(file_path(data_dir_, key), ec);
}

std::optional<std::string> TileStore::get(const TileKey& key) const {
  if (kind_ == Kind::Memory) return std::nullopt;
  return read_whole_file(file_path(data_dir_, key));
}

void TileStore::place(const std::string& job, int frame, Tile tile,
                      const std::function<FrameImage()>& make_image) {
  if (kind_ != Kind::Memory) return;
  std::lock_guard lock(mu_);
  const FrameId id{job, frame};
  if (written_.count(id)) return;
  auto& image = images_[id];
  if (!image) image = std::make_unique<FrameImage>(make_image());
  image->place(std::move(tile));
}

const FrameImage* TileStore::frame_image(const std::string& job, int frame) const {
  std::lock_guard lock(mu_);
  auto it = images_.find({job, frame});
  return it == images_.end() ? nullptr : it->second.get();
}

void TileStore::frame_written(const std::string& job, int frame) {
  if (kind_ != Kind::Memory) return;
  std::lock_guard lock(mu_);
  written_.insert({job, frame});
  images_.erase({job, frame});
}

}  // namespace reyes
