#pragma once
// Whether the coordinator's data dir has room for new work (uploads, jobs, tiles): free
// space (statvfs) above a reserve, and every job store write through. Asked by the gRPC
// adapters before they accept work, so a full disk turns into RESOURCE_EXHAUSTED "data dir
// full" instead of an abort; asking also retries the store's waiting writes, so the
// coordinator resumes by itself once space returns.
#include <filesystem>
#include <string>

namespace reyes {

class JobStore;

class DataDirGuard {
 public:
  // store may be null (then only free space counts).
  DataDirGuard(std::filesystem::path dir, long long min_free_bytes, JobStore* store);
  // "" when there is room; otherwise why not, starting with "data dir full".
  std::string refusal() const;
  // Free bytes for an unprivileged writer in the data dir; -1 when statvfs fails.
  long long free_bytes() const;
  long long min_free_bytes() const { return min_free_; }

 private:
  std::filesystem::path dir_;
  long long min_free_;
  JobStore* store_;
};

// "data dir full: <detail>; try again later" (the text clients and tests look for).
std::string data_dir_full(const std::string& detail);

}  // namespace reyes
