#pragma once
// Durable coordinator state in SQLite: jobs, bucket states and the maps make tasks made. Every
// change is committed before the caller acknowledges it. Tiles themselves live in files
// (TileFiles).
//
// Writes never throw. One that fails (SQLITE_FULL on a full disk, an I/O error) is kept,
// in order with every later write, and tried again by the next write or retry_pending()
// until it goes through; meanwhile healthy() is false and the caller's in-memory state is
// the truth. A write SQLite refuses for any other reason (a bug, not the disk) is logged
// and dropped so it cannot hold the queue.
#include <sqlite3.h>

#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "coordinator/job_types.h"

namespace reyes {

class JobStore {
 public:
  // Opens (creating if needed) data_dir/coordinator.db. Throws std::runtime_error on failure.
  // Commits survive a killed process either way (WAL); fsync = true also survives a
  // machine crash (synchronous=FULL), at one fsync per commit.
  explicit JobStore(const std::filesystem::path& db_path, bool fsync = false);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  void insert_job(const JobRec& job);
  void update_job(const JobRec& job);  // state, error, outputs
  struct DoneBucket {
    std::string job;
    int frame, bucket;
    std::string digest;
  };
  // Buckets whose tiles are stored, in one transaction.
  void set_buckets_done(const std::vector<DoneBucket>& done);
  void set_bucket_attempts(const std::string& job, int frame, int bucket, int attempts);
  void set_frame_written(const std::string& job, int frame,
                         const std::vector<std::string>& outputs);
  // A make task's map, stored as a blob (its digest and size).
  void set_make_done(const std::string& job, int make, const std::string& digest, long long size);
  // Run-time warnings of a job, each kept once.
  void add_warnings(const std::string& job, const std::vector<std::string>& warnings);

  struct StoredBucket {
    int frame, bucket, state, attempts;
    std::string digest;
  };
  struct StoredJob {
    JobRec job;  // frames empty: the scene is analyzed again on load; warnings: run-time ones
    std::vector<StoredBucket> buckets;
    std::vector<std::pair<int, std::vector<std::string>>> written_frames;
    std::vector<std::pair<int, BundleEntry>> made;  // make task -> its map (path empty)
  };
  std::vector<StoredJob> load_all();

  // False while some write waits to be retried (the data dir was full, say).
  bool healthy() const;
  std::string last_error() const;
  size_t pending_writes() const;
  // Tries the waiting writes again, in order; true when none is left.
  bool retry_pending();
  // Caps the database at about max_bytes (0: no cap); a write past the cap fails as it
  // would on a full disk (SQLITE_FULL). For tests, and for operators who want a bound.
  void limit_size(long long max_bytes);

 private:
  using Write = std::function<void()>;  // runs under mu_; throws on an SQLite error
  void exec(const std::string& sql);
  void write_locked(Write w);
  bool flush_locked();
  sqlite3* db_ = nullptr;
  mutable std::mutex mu_;
  std::deque<Write> pending_;  // failed writes and those after them, oldest first
  std::string last_error_;
};

}  // namespace reyes
