#include "common/bundle/blob_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/core/sha256.h"

namespace reyes {

bool write_file_durably(const std::filesystem::path& path, const std::string& data, bool sync) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(reinterpret_cast<uintptr_t>(&data));
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return false;
  size_t off = 0;
  while (off < data.size()) {
    ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n <= 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      return false;
    }
    off += static_cast<size_t>(n);
  }
  bool ok = !sync || ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return false;
  }
  if (!sync) return true;
  int dfd = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

std::optional<std::string> read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

BlobStore::BlobStore(std::filesystem::path dir, long long max_bytes)
    : dir_(std::move(dir)), max_bytes_(max_bytes) {
  std::filesystem::create_directories(dir_);
}

std::filesystem::path BlobStore::path_of(const std::string& digest) const { return dir_ / digest; }

bool BlobStore::has(const std::string& digest) const {
  if (!is_sha256_hex(digest)) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(path_of(digest), ec);
}

bool BlobStore::put(const std::string& digest, const std::string& data, std::string* error) {
  if (!is_sha256_hex(digest)) {
    if (error) *error = "not a SHA-256 digest: " + digest;
    return false;
  }
  if (sha256_hex(data) != digest) {
    if (error) *error = "blob content does not match its digest " + digest;
    return false;
  }
  std::lock_guard lock(mu_);
  if (!write_file_durably(path_of(digest), data)) {
    if (error) *error = "cannot write blob " + digest;
    return false;
  }
  if (max_bytes_ > 0) evict_locked();
  return true;
}

std::optional<std::string> BlobStore::get(const std::string& digest) const {
  if (!is_sha256_hex(digest)) return std::nullopt;
  auto data = read_whole_file(path_of(digest));
  if (data) {
    std::error_code ec;  // touch for LRU eviction
    std::filesystem::last_write_time(path_of(digest), std::filesystem::file_time_type::clock::now(),
                                     ec);
  }
  return data;
}

long long BlobStore::bytes() const {
  long long total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec))
    if (e.is_regular_file(ec)) total += static_cast<long long>(e.file_size(ec));
  return total;
}

void BlobStore::evict_locked() {
  struct Item {
    std::filesystem::path p;
    std::filesystem::file_time_type t;
    long long size;
  };
  std::vector<Item> items;
  long long total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    if (!e.is_regular_file(ec)) continue;
    Item it{e.path(), e.last_write_time(ec), static_cast<long long>(e.file_size(ec))};
    total += it.size;
    items.push_back(it);
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.t < b.t; });
  for (const auto& it : items) {
    if (total <= max_bytes_) break;
    std::filesystem::remove(it.p, ec);
    total -= it.size;
  }
}

}  // namespace reyes
