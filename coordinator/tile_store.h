#pragma once
// Where the coordinator keeps the tiles it has accepted until their frame is written: files
// under data/tiles/<job>/<frame>/, which a restarted coordinator finds again (written before a
// tile is acknowledged, fsynced with --fsync), or memory, for the embedded farm, whose data
// folder goes with the process and whose coordinator is never restarted.
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

namespace reyes {

struct TileKey {
  std::string job;
  int frame = 0, bucket = 0;
  std::string digest;
};

class TileStore {
 public:
  enum class Kind { Files, Memory };
  TileStore(std::filesystem::path data_dir, Kind kind, bool fsync);

  bool has(const TileKey& key) const;
  // Keeps the bytes (nothing to do when the tile is there already). False on failure, with
  // the errno in *error_number (ENOSPC: the disk is full).
  bool put(const TileKey& key, const std::string& bytes, int* error_number);
  std::optional<std::string> get(const TileKey& key) const;
  // The frame is written: in memory its tiles are freed, and later ones (duplicates) are not
  // kept. Files stay, as the job's record of what was rendered.
  void frame_written(const std::string& job, int frame);

  // Where a bucket's tile file lives under the data folder.
  static std::filesystem::path file_path(const std::filesystem::path& data_dir, const TileKey& key);

 private:
  std::string memory_key(const TileKey& key) const;
  std::filesystem::path data_dir_;
  Kind kind_;
  bool fsync_;
  mutable std::mutex mu_;                                 // guards the two below
  std::unordered_map<std::string, std::string> memory_;   // Memory: key -> tile bytes
  std::set<std::pair<std::string, int>> written_frames_;  // Memory: frames freed
};

}  // namespace reyes
