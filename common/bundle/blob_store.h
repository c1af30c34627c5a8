#pragma once
// A content-addressed store of blobs in a folder (one file per SHA-256), written by
// temp-file + fsync + rename so a blob is either whole or absent. Optionally bounded in
// size: the least recently used blobs are evicted (workers' caches).
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>

namespace reyes {

class BlobStore {
 public:
  // max_bytes 0: unbounded.
  explicit BlobStore(std::filesystem::path dir, long long max_bytes = 0);
  bool has(const std::string& digest) const;
  // Verifies the digest before storing; false (with error) when it does not match.
  bool put(const std::string& digest, const std::string& data, std::string* error);
  std::optional<std::string> get(const std::string& digest) const;
  std::filesystem::path path_of(const std::string& digest) const;
  long long bytes() const;

 private:
  void evict_locked();
  std::filesystem::path dir_;
  long long max_bytes_;
  mutable std::mutex mu_;
};

// Writes `data` to `path` durably: temp file, fsync, rename, fsync of the folder.
// sync=false skips the fsyncs (for caches and the embedded farm).
bool write_file_durably(const std::filesystem::path& path, const std::string& data,
                        bool sync = true);
std::optional<std::string> read_whole_file(const std::filesystem::path& path);

}  // namespace reyes
