#pragma once
// Where the coordinator keeps the tiles it has accepted until their frame is written.
//
// Files: under data/tiles/<job>/<frame>/, written before a tile is acknowledged (fsynced with
// --fsync) and found again by a restarted coordinator; the frame writer reads them back.
// Memory: for the embedded farm, whose data folder goes with the process and whose
// coordinator is never restarted. Nothing is kept before a tile is accepted; each accepted
// tile is placed at once into its frame's image, so the frame costs one image, not its
// tiles and then an image.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "common/image/frame_image.h"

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
  Kind kind() const { return kind_; }

  // Files: stores the bytes (nothing to do when the tile is there already); false on failure,
  // with the errno in *error_number (ENOSPC: the disk is full). Memory: keeps nothing (true).
  bool put(const TileKey& key, const std::string& bytes, int* error_number);
  // Files only (Memory: none): a stored tile's presence and bytes.
  bool has(const TileKey& key) const;
  std::optional<std::string> get(const TileKey& key) const;

  // Memory only: an accepted tile goes into its frame's image, made by `make_image` for the
  // frame's first tile.
  void place(const std::string& job, int frame, Tile tile,
             const std::function<FrameImage()>& make_image);
  // Memory only: the frame's image with every tile placed so far (null: none, or Files). It
  // stays until frame_written.
  const FrameImage* frame_image(const std::string& job, int frame) const;
  // The frame is written: in memory its image is freed and later tiles (duplicates) are not
  // placed. Files stay, as the job's record of what was rendered.
  void frame_written(const std::string& job, int frame);

  // Where a bucket's tile file lives under the data folder.
  static std::filesystem::path file_path(const std::filesystem::path& data_dir, const TileKey& key);

 private:
  using FrameId = std::pair<std::string, int>;
  std::filesystem::path data_dir_;
  Kind kind_;
  bool fsync_;
  mutable std::mutex mu_;                                  // guards the two below
  std::map<FrameId, std::unique_ptr<FrameImage>> images_;  // Memory: frames being rendered
  std::set<FrameId> written_;                              // Memory: frames freed
};

}  // namespace reyes
