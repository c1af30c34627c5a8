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

std::string TileStore::memory_key(const TileKey& key) const {
  return key.job + "/" + std::to_string(key.frame) + "/" + std::to_string(key.bucket) + "-" +
         key.digest;
}

bool TileStore::has(const TileKey& key) const {
  if (kind_ == Kind::Files) {
    std::error_code ec;
    return std::filesystem::is_regular_file(file_path(data_dir_, key), ec);
  }
  std::lock_guard lock(mu_);
  return memory_.count(memory_key(key)) > 0;
}

bool TileStore::put(const TileKey& key, const std::string& bytes, int* error_number) {
  if (kind_ == Kind::Files)
    return has(key) || write_file_durably(file_path(data_dir_, key), bytes, fsync_, error_number);
  std::lock_guard lock(mu_);
  if (!written_frames_.count({key.job, key.frame})) memory_.try_emplace(memory_key(key), bytes);
  return true;
}

std::optional<std::string> TileStore::get(const TileKey& key) const {
  if (kind_ == Kind::Files) return read_whole_file(file_path(data_dir_, key));
  std::lock_guard lock(mu_);
  auto it = memory_.find(memory_key(key));
  if (it == memory_.end()) return std::nullopt;
  return it->second;
}

void TileStore::frame_written(const std::string& job, int frame) {
  if (kind_ == Kind::Files) return;
  std::lock_guard lock(mu_);
  written_frames_.insert({job, frame});
  const std::string prefix = job + "/" + std::to_string(frame) + "/";
  std::erase_if(memory_, [&](const auto& kv) { return kv.first.rfind(prefix, 0) == 0; });
}

}  // namespace reyes
