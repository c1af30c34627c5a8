#include "common/bundle/blob_store.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace reyes {

namespace {

// Writes all of data to fd; 0 or the errno of the failed write.
int write_all(int fd, std::string_view data) {
  size_t off = 0;
  while (off < data.size()) {  // each pass writes at least one byte or returns
    ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    off += static_cast<size_t>(n);
  }
  return 0;
}

void sync_folder(const std::filesystem::path& dir) {
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd < 0) return;
  ::fsync(dfd);
  ::close(dfd);
}

// Closes fd (fsynced first when sync) and renames tmp to dst; 0 or the errno that failed.
// The temp file is gone afterwards either way.
int finish_temp_file(int fd, const std::filesystem::path& tmp, const std::filesystem::path& dst,
                     bool sync) {
  int err = (sync && ::fsync(fd) != 0) ? errno : 0;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp.c_str(), dst.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    return err;
  }
  if (sync) sync_folder(dst.parent_path());
  return 0;
}

}  // namespace

bool is_disk_full_errno(int error_number) { return error_number == ENOSPC || error_number == EDQUOT; }

bool write_file_durably(const std::filesystem::path& path, const std::string& data, bool sync,
                        int* error_number) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(reinterpret_cast<uintptr_t>(&data));
  int err = 0;
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    err = errno;
  } else if ((err = write_all(fd, data)) != 0) {
    ::close(fd);
    ::unlink(tmp.c_str());
  } else {
    err = finish_temp_file(fd, tmp, path, sync);
  }
  if (error_number) *error_number = err;
  return err == 0;
}

std::optional<std::string> read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ReadResult read_file_chunks(const std::filesystem::path& path, size_t chunk_bytes,
                            const ChunkFn& fn) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return ReadResult::Missing;
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return ReadResult::Missing;
  }
  const long long size = st.st_size;
  std::string buf(std::min<long long>(std::max<long long>(size, 1), chunk_bytes), '\0');
  ReadResult result = ReadResult::Ok;
  long long off = 0;
  // Bounded by the size fstat gave: a read that returns nothing early ends it.
  for (bool first = true; first || off < size; first = false) {
    const size_t want = size == 0 ? 0 : static_cast<size_t>(std::min<long long>(
                                            static_cast<long long>(buf.size()), size - off));
    ssize_t n = want == 0 ? 0 : ::read(fd, buf.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 || (n == 0 && size > 0)) {
      result = ReadResult::Missing;  // the file shrank or cannot be read
      break;
    }
    off += n;
    if (!fn(std::string_view(buf.data(), static_cast<size_t>(n)), off >= size)) {
      result = ReadResult::Stopped;
      break;
    }
  }
  ::close(fd);
  return result;
}

// ---- Writer ----------------------------------------------------------------------------

BlobStore::Writer::Writer(BlobStore* store, std::string digest, long long max_bytes)
    : store_(store), digest_(std::move(digest)), max_bytes_(max_bytes) {
  if (!is_sha256_hex(digest_)) {
    fail(WriteError::BadDigest, "not a SHA-256 digest: " + digest_);
    return;
  }
  tmp_ = store_->new_temp_path(digest_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd_ < 0) {
    int err = errno;
    fail(is_disk_full_errno(err) ? WriteError::DiskFull : WriteError::Io,
         "cannot write blob " + digest_ + ": " + std::strerror(err));
  }
}

BlobStore::Writer::~Writer() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());  // abandoned: nothing of it stays
}

void BlobStore::Writer::fail(WriteError e, std::string message) {
  if (error_ == WriteError::None) {
    error_ = e;
    message_ = std::move(message);
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
}

bool BlobStore::Writer::write(std::string_view chunk) {
  if (!ok()) return false;
  bytes_ += static_cast<long long>(chunk.size());
  if (max_bytes_ > 0 && bytes_ > max_bytes_) {
    fail(WriteError::TooBig, "blob " + digest_ + " exceeds the limit of " +
                                 std::to_string(max_bytes_) + " bytes");
    return false;
  }
  hash_.update(chunk);
  if (int err = write_all(fd_, chunk); err != 0) {
    fail(is_disk_full_errno(err) ? WriteError::DiskFull : WriteError::Io,
         "cannot write blob " + digest_ + ": " + std::strerror(err));
    return false;
  }
  return true;
}

bool BlobStore::Writer::commit() {
  if (!ok()) return false;
  if (hash_.hex() != digest_) {
    fail(WriteError::BadDigest, "blob content does not match its digest " + digest_);
    return false;
  }
  int fd = fd_;
  fd_ = -1;
  if (int err = finish_temp_file(fd, tmp_, store_->path_of(digest_), true); err != 0) {
    fail(is_disk_full_errno(err) ? WriteError::DiskFull : WriteError::Io,
         "cannot write blob " + digest_ + ": " + std::strerror(err));
    return false;
  }
  tmp_.clear();  // renamed into place: nothing to remove
  store_->installed(digest_);
  return true;
}

// ---- BlobStore -------------------------------------------------------------------------

namespace {
// The writer's pid in a temp file's name ("<digest>.<pid>.<n>"), or 0.
long temp_owner(const std::string& name) {
  size_t last = name.rfind('.');
  size_t first = last == std::string::npos || last == 0 ? std::string::npos : name.rfind('.', last - 1);
  if (first == std::string::npos) return 0;
  try {
    return std::stol(name.substr(first + 1, last - first - 1));
  } catch (const std::exception&) {
    return 0;
  }
}
}  // namespace

BlobStore::BlobStore(std::filesystem::path dir, long long max_bytes)
    : dir_(std::move(dir)), incoming_(dir_ / ".incoming"), max_bytes_(max_bytes) {
  std::filesystem::create_directories(incoming_);
  // Temp files whose writer is gone (a killed process) are removed; those of a live
  // process sharing the folder are left to it.
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(incoming_, ec)) {
    long pid = temp_owner(e.path().filename().string());
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH))
      std::filesystem::remove(e.path(), ec);
  }
}

std::filesystem::path BlobStore::path_of(const std::string& digest) const { return dir_ / digest; }

std::filesystem::path BlobStore::new_temp_path(const std::string& digest) {
  return incoming_ / (digest + "." + std::to_string(::getpid()) + "." +
                      std::to_string(next_temp_.fetch_add(1)));
}

bool BlobStore::has(const std::string& digest) const {
  if (!is_sha256_hex(digest)) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(path_of(digest), ec);
}

long long BlobStore::size_of(const std::string& digest) const {
  if (!has(digest)) return -1;
  std::error_code ec;
  auto size = std::filesystem::file_size(path_of(digest), ec);
  return ec ? -1 : static_cast<long long>(size);
}

std::unique_ptr<BlobStore::Writer> BlobStore::begin_put(const std::string& digest,
                                                        long long max_bytes) {
  return std::unique_ptr<Writer>(new Writer(this, digest, max_bytes));
}

void BlobStore::installed(const std::string& digest) {
  if (max_bytes_ <= 0) return;
  std::lock_guard lock(mu_);
  evict_locked(path_of(digest));
}

bool BlobStore::put(const std::string& digest, const std::string& data, std::string* error) {
  auto w = begin_put(digest);
  if (w->write(data) && w->commit()) return true;
  if (error) *error = w->message();
  return false;
}

void BlobStore::touch(const std::string& digest) const {
  std::error_code ec;  // for LRU eviction
  std::filesystem::last_write_time(path_of(digest), std::filesystem::file_time_type::clock::now(),
                                   ec);
}

std::optional<std::string> BlobStore::get(const std::string& digest) const {
  if (!is_sha256_hex(digest)) return std::nullopt;
  auto data = read_whole_file(path_of(digest));
  if (data) touch(digest);
  return data;
}

ReadResult BlobStore::read_chunks(const std::string& digest, const ChunkFn& fn) const {
  if (!is_sha256_hex(digest)) return ReadResult::Missing;
  ReadResult r = read_file_chunks(path_of(digest), kChunkBytes, fn);
  if (r != ReadResult::Missing) touch(digest);
  return r;
}

long long BlobStore::bytes() const {
  long long total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec))
    if (e.is_regular_file(ec)) total += static_cast<long long>(e.file_size(ec));
  return total;
}

void BlobStore::evict_locked(const std::filesystem::path& keep) {
  struct Item {
    std::filesystem::path p;
    std::filesystem::file_time_type t;
    long long size;
  };
  std::vector<Item> items;
  long long total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    if (!e.is_regular_file(ec) || e.path() == keep) continue;
    Item it{e.path(), e.last_write_time(ec), static_cast<long long>(e.file_size(ec))};
    total += it.size;
    items.push_back(it);
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.t < b.t; });
  std::error_code kec;
  auto kept = std::filesystem::file_size(keep, kec);
  if (!kec) total += static_cast<long long>(kept);
  for (const auto& it : items) {
    if (total <= max_bytes_) break;
    std::filesystem::remove(it.p, ec);
    total -= it.size;
  }
}

}  // namespace reyes
