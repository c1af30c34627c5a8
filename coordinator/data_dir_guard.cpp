#include "coordinator/data_dir_guard.h"

#include <sys/statvfs.h>

#include "coordinator/job_store.h"

namespace reyes {

namespace {
std::string mib(long long bytes) { return std::to_string(bytes >> 20) + " MiB"; }
}  // namespace

std::string data_dir_full(const std::string& detail) {
  return "data dir full: " + detail + "; try again later";
}

DataDirGuard::DataDirGuard(std::filesystem::path dir, long long min_free_bytes, JobStore* store)
    : dir_(std::move(dir)), min_free_(min_free_bytes), store_(store) {}

long long DataDirGuard::free_bytes() const {
  struct statvfs st {};
  if (::statvfs(dir_.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.f_bavail) * static_cast<long long>(st.f_frsize);
}

std::string DataDirGuard::refusal() const {
  const long long free = free_bytes();
  // At or under the reserve (a reserve of 0 still refuses a disk with nothing free).
  if (free >= 0 && free <= min_free_)
    return data_dir_full(mib(free) + " free in " + dir_.string() + ", the reserve is " +
                         mib(min_free_) + " (--min-free-mb)");
  if (store_ && !store_->retry_pending())
    return data_dir_full("the job store cannot write (" + store_->last_error() + ")");
  return "";
}

}  // namespace reyes
