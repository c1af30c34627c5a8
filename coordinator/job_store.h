#pragma once
// Durable coordinator state in SQLite: jobs and bucket states. Every change is committed
// before the caller acknowledges it. Tiles themselves live in files (TileFiles).
#include <sqlite3.h>

#include <filesystem>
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
  void set_bucket_done(const std::string& job, int frame, int bucket, const std::string& digest);
  void set_bucket_attempts(const std::string& job, int frame, int bucket, int attempts);
  void set_frame_written(const std::string& job, int frame,
                         const std::vector<std::string>& outputs);

  struct StoredBucket {
    int frame, bucket, state, attempts;
    std::string digest;
  };
  struct StoredJob {
    JobRec job;  // frames empty: the scene is analyzed again on load
    std::vector<StoredBucket> buckets;
    std::vector<std::pair<int, std::vector<std::string>>> written_frames;
  };
  std::vector<StoredJob> load_all();

 private:
  void exec(const std::string& sql);
  sqlite3* db_ = nullptr;
  std::mutex mu_;
};

}  // namespace reyes
