#pragma once
// A content-addressed store of blobs in a folder (one file per SHA-256), written by
// temp-file + fsync + rename so a blob is either whole or absent. Blobs stream in and out
// in chunks (Writer, read_chunks): memory per transfer is one chunk, whatever the blob's
// size. Optionally bounded in size: the least recently used blobs are evicted (workers'
// caches).
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "common/core/sha256.h"

namespace reyes {

// Why a write failed. DiskFull is ENOSPC or EDQUOT: worth retrying once space returns.
enum class WriteError { None, BadDigest, TooBig, DiskFull, Io };

// What a chunked read ended with.
enum class ReadResult { Ok, Missing, Stopped };

// Called once per chunk of a file (one empty chunk for an empty file); false stops the read.
using ChunkFn = std::function<bool(std::string_view chunk, bool last)>;

class BlobStore {
 public:
  static constexpr size_t kChunkBytes = 1 << 20;

  // One blob being streamed into the store: every chunk goes to a temp file in the blob
  // folder and into an incremental SHA-256, and is not kept. commit() checks the digest
  // and renames the file into place; a failed or abandoned (destroyed before commit)
  // writer removes its temp file.
  class Writer {
   public:
    ~Writer();
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;
    // False (and the writer is failed) once the bytes pass the limit or a write fails.
    bool write(std::string_view chunk);
    // Verifies the digest, fsyncs and renames into place; false leaves no file behind.
    bool commit();
    bool ok() const { return error_ == WriteError::None; }
    WriteError error() const { return error_; }
    const std::string& message() const { return message_; }
    long long bytes() const { return bytes_; }  // received so far

   private:
    friend class BlobStore;
    Writer(BlobStore* store, std::string digest, long long max_bytes);
    void fail(WriteError e, std::string message);
    BlobStore* store_;
    std::string digest_;
    long long max_bytes_;
    std::filesystem::path tmp_;
    int fd_ = -1;
    long long bytes_ = 0;
    Sha256 hash_;
    WriteError error_ = WriteError::None;
    std::string message_;
  };

  // max_bytes 0: unbounded. Temp files a killed process left behind are removed.
  explicit BlobStore(std::filesystem::path dir, long long max_bytes = 0);
  bool has(const std::string& digest) const;
  // Starts streaming the blob `digest` in; max_bytes > 0 refuses a blob that grows past
  // it. Check ok() on the result: a bad digest or an uncreatable temp file fails at once.
  std::unique_ptr<Writer> begin_put(const std::string& digest, long long max_bytes = 0);
  // Verifies the digest before storing; false (with error) when it does not match.
  bool put(const std::string& digest, const std::string& data, std::string* error);
  std::optional<std::string> get(const std::string& digest) const;
  // Streams a stored blob in chunks of kChunkBytes (touching it for LRU eviction).
  ReadResult read_chunks(const std::string& digest, const ChunkFn& fn) const;
  std::filesystem::path path_of(const std::string& digest) const;
  // The size of a stored blob, or -1 when it is not there.
  long long size_of(const std::string& digest) const;
  long long bytes() const;

 private:
  std::filesystem::path new_temp_path(const std::string& digest);
  // A writer renamed `digest` into place: evict others (least recently used) if bounded.
  void installed(const std::string& digest);
  void evict_locked(const std::filesystem::path& keep);
  void touch(const std::string& digest) const;
  std::filesystem::path dir_;
  std::filesystem::path incoming_;  // dir_/.incoming: temp files of writes in progress
  long long max_bytes_;
  std::atomic<unsigned long long> next_temp_{0};
  mutable std::mutex mu_;
};

// Writes `data` to `path` durably: temp file, fsync, rename, fsync of the folder.
// sync=false skips the fsyncs (for caches and the embedded farm). On failure *error_number
// (when given) is the errno of the step that failed (ENOSPC: the disk is full).
bool write_file_durably(const std::filesystem::path& path, const std::string& data,
                        bool sync = true, int* error_number = nullptr);
std::optional<std::string> read_whole_file(const std::filesystem::path& path);
// Reads a file in chunks of at most chunk_bytes, one buffer for the whole read.
ReadResult read_file_chunks(const std::filesystem::path& path, size_t chunk_bytes,
                            const ChunkFn& fn);
// ENOSPC or EDQUOT.
bool is_disk_full_errno(int error_number);

}  // namespace reyes
