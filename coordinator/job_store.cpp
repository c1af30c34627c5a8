#include "coordinator/job_store.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace reyes {

namespace {

// An SQLite failure with its result code, so a full disk can be told from a bug.
struct SqliteError : std::runtime_error {
  int rc;
  SqliteError(int code, const std::string& what) : std::runtime_error(what), rc(code) {}
};

// Worth retrying later: the disk (full, I/O error) or another connection holding a lock.
bool transient(int rc) {
  int primary = rc & 0xff;
  return primary == SQLITE_FULL || primary == SQLITE_IOERR || primary == SQLITE_BUSY ||
         primary == SQLITE_LOCKED || primary == SQLITE_CANTOPEN || primary == SQLITE_PROTOCOL;
}

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql) {
    if (int rc = sqlite3_prepare_v2(db, sql, -1, &s, nullptr); rc != SQLITE_OK)
      throw SqliteError(rc, std::string("sqlite prepare: ") + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s); }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, long long v) {
    sqlite3_bind_int64(s, i, v);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s, i, v);
    return *this;
  }
  void run(sqlite3* db) {
    int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) {
      std::string what = std::string("sqlite step: ") + sqlite3_errmsg(db);
      sqlite3_reset(s);
      throw SqliteError(rc, what);
    }
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }
  std::string text(int c) {
    auto p = sqlite3_column_text(s, c);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
};

std::string join_lines(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}
std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

}  // namespace

JobStore::JobStore(const std::filesystem::path& db_path, bool fsync) {
  std::filesystem::create_directories(db_path.parent_path());
  if (sqlite3_open(db_path.c_str(), &db_) != SQLITE_OK)
    throw std::runtime_error("cannot open " + db_path.string() + ": " + sqlite3_errmsg(db_));
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec(fsync ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  exec(
      "CREATE TABLE IF NOT EXISTS jobs (id TEXT PRIMARY KEY, name TEXT, priority INTEGER, "
      "seq INTEGER, state INTEGER, error TEXT, manifest TEXT, bucket_size INTEGER, started REAL, "
      "finished REAL, output_override TEXT)");
  exec(
      "CREATE TABLE IF NOT EXISTS buckets (job TEXT, frame INTEGER, bucket INTEGER, state INTEGER, "
      "attempts INTEGER, digest TEXT, PRIMARY KEY (job, frame, bucket))");
  exec(
      "CREATE TABLE IF NOT EXISTS frames (job TEXT, frame INTEGER, outputs TEXT, "
      "PRIMARY KEY (job, frame))");
  exec(
      "CREATE TABLE IF NOT EXISTS makes (job TEXT, make INTEGER, digest TEXT, size INTEGER, "
      "PRIMARY KEY (job, make))");
  // Run-time warnings workers sent (the scene's own come back with its cached analysis).
  exec("CREATE TABLE IF NOT EXISTS warnings (job TEXT, text TEXT, PRIMARY KEY (job, text))");
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::exec(const std::string& sql) {
  char* err = nullptr;
  if (int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err); rc != SQLITE_OK) {
    std::string m = err ? err : "?";
    sqlite3_free(err);
    throw SqliteError(rc, "sqlite: " + m + " in " + sql);
  }
}

void JobStore::write_locked(Write w) {
  pending_.push_back(std::move(w));
  flush_locked();
}

bool JobStore::flush_locked() {
  size_t budget = pending_.size();  // each pass retires one write or stops
  for (; budget > 0 && !pending_.empty(); --budget) {
    try {
      pending_.front()();
    } catch (const SqliteError& e) {
      if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      if (last_error_ != e.what())
        spdlog::error("event=store_write_failed pending={} error=\"{}\"", pending_.size(),
                      e.what());
      last_error_ = e.what();
      if (transient(e.rc)) return false;  // kept: tried again later, in order
    }
    pending_.pop_front();
  }
  if (pending_.empty() && !last_error_.empty()) {
    spdlog::info("event=store_recovered");
    last_error_.clear();
  }
  return pending_.empty();
}

bool JobStore::healthy() const {
  std::lock_guard lock(mu_);
  return pending_.empty();
}

std::string JobStore::last_error() const {
  std::lock_guard lock(mu_);
  return last_error_;
}

size_t JobStore::pending_writes() const {
  std::lock_guard lock(mu_);
  return pending_.size();
}

bool JobStore::retry_pending() {
  std::lock_guard lock(mu_);
  return flush_locked();
}

void JobStore::limit_size(long long max_bytes) {
  std::lock_guard lock(mu_);
  long long page = 4096;
  {
    Stmt s(db_, "PRAGMA page_size");
    if (sqlite3_step(s.s) == SQLITE_ROW) page = sqlite3_column_int64(s.s, 0);
  }
  const long long pages = max_bytes > 0 ? std::max(1LL, max_bytes / page) : 4294967294LL;
  sqlite3_exec(db_, ("PRAGMA max_page_count=" + std::to_string(pages)).c_str(), nullptr, nullptr,
               nullptr);
}

void JobStore::insert_job(const JobRec& j) {
  std::lock_guard lock(mu_);
  write_locked([this, j] {
    exec("BEGIN");
    Stmt s(db_, "INSERT OR REPLACE INTO jobs VALUES (?,?,?,?,?,?,?,?,?,?,?)");
    s.bind(1, j.id)
        .bind(2, j.name)
        .bind(3, (long long)j.priority)
        .bind(4, j.seq)
        .bind(5, (long long)j.state)
        .bind(6, j.error)
        .bind(7, j.manifest.serialize())
        .bind(8, (long long)j.bucket_size)
        .bind(9, j.started)
        .bind(10, j.finished)
        .bind(11, j.output_override);
    s.run(db_);
    Stmt b(db_, "INSERT OR REPLACE INTO buckets VALUES (?,?,?,0,0,'')");
    for (size_t f = 0; f < j.frames.size(); ++f)
      for (size_t k = 0; k < j.frames[f].buckets.size(); ++k) {
        b.bind(1, j.id).bind(2, (long long)f).bind(3, (long long)k);
        b.run(db_);
      }
    exec("COMMIT");  // a failure here rolls back in flush_locked
  });
}

void JobStore::update_job(const JobRec& j) {
  std::lock_guard lock(mu_);
  write_locked([this, state = j.state, error = j.error, started = j.started, finished = j.finished,
                id = j.id] {
    Stmt s(db_, "UPDATE jobs SET state=?, error=?, started=?, finished=? WHERE id=?");
    s.bind(1, (long long)state).bind(2, error).bind(3, started).bind(4, finished).bind(5, id);
    s.run(db_);
  });
}

void JobStore::set_buckets_done(const std::vector<DoneBucket>& done) {
  std::lock_guard lock(mu_);
  write_locked([this, done] {
    exec("BEGIN");
    Stmt s(db_, "UPDATE buckets SET state=2, digest=? WHERE job=? AND frame=? AND bucket=?");
    for (const DoneBucket& d : done) {
      s.bind(1, d.digest).bind(2, d.job).bind(3, (long long)d.frame).bind(4, (long long)d.bucket);
      s.run(db_);
    }
    exec("COMMIT");  // a failure here rolls back in flush_locked
  });
}

void JobStore::set_bucket_attempts(const std::string& job, int frame, int bucket, int attempts) {
  std::lock_guard lock(mu_);
  write_locked([this, job, frame, bucket, attempts] {
    Stmt s(db_, "UPDATE buckets SET attempts=? WHERE job=? AND frame=? AND bucket=?");
    s.bind(1, (long long)attempts)
        .bind(2, job)
        .bind(3, (long long)frame)
        .bind(4, (long long)bucket);
    s.run(db_);
  });
}

void JobStore::set_frame_written(const std::string& job, int frame,
                                 const std::vector<std::string>& outputs) {
  std::lock_guard lock(mu_);
  write_locked([this, job, frame, text = join_lines(outputs)] {
    Stmt s(db_, "INSERT OR REPLACE INTO frames VALUES (?,?,?)");
    s.bind(1, job).bind(2, (long long)frame).bind(3, text);
    s.run(db_);
  });
}

void JobStore::set_make_done(const std::string& job, int make, const std::string& digest,
                             long long size) {
  std::lock_guard lock(mu_);
  write_locked([this, job, make, digest, size] {
    Stmt s(db_, "INSERT OR REPLACE INTO makes VALUES (?,?,?,?)");
    s.bind(1, job).bind(2, (long long)make).bind(3, digest).bind(4, size);
    s.run(db_);
  });
}

void JobStore::add_warnings(const std::string& job, const std::vector<std::string>& warnings) {
  std::lock_guard lock(mu_);
  write_locked([this, job, warnings] {
    exec("BEGIN");
    for (const std::string& w : warnings) {
      Stmt s(db_, "INSERT OR IGNORE INTO warnings VALUES (?,?)");
      s.bind(1, job).bind(2, w);
      s.run(db_);
    }
    exec("COMMIT");
  });
}

std::vector<JobStore::StoredJob> JobStore::load_all() {
  std::lock_guard lock(mu_);
  std::vector<StoredJob> out;
  std::map<std::string, size_t> index;
  {
    Stmt s(db_,
           "SELECT id, name, priority, seq, state, error, manifest, bucket_size, started, "
           "finished, output_override "
           "FROM jobs ORDER BY seq");
    while (sqlite3_step(s.s) == SQLITE_ROW) {
      StoredJob sj;
      sj.job.id = s.text(0);
      sj.job.name = s.text(1);
      sj.job.priority = sqlite3_column_int(s.s, 2);
      sj.job.seq = sqlite3_column_int64(s.s, 3);
      sj.job.state = static_cast<JobState>(sqlite3_column_int(s.s, 4));
      sj.job.error = s.text(5);
      Manifest::parse(s.text(6), sj.job.manifest, nullptr);
      sj.job.bucket_size = sqlite3_column_int(s.s, 7);
      sj.job.started = sqlite3_column_double(s.s, 8);
      sj.job.finished = sqlite3_column_double(s.s, 9);
      sj.job.output_override = s.text(10);
      index[sj.job.id] = out.size();
      out.push_back(std::move(sj));
    }
  }
  {
    Stmt s(db_, "SELECT job, frame, bucket, state, attempts, digest FROM buckets");
    while (sqlite3_step(s.s) == SQLITE_ROW) {
      auto it = index.find(s.text(0));
      if (it == index.end()) continue;
      out[it->second].buckets.push_back({sqlite3_column_int(s.s, 1), sqlite3_column_int(s.s, 2),
                                         sqlite3_column_int(s.s, 3), sqlite3_column_int(s.s, 4),
                                         s.text(5)});
    }
  }
  {
    Stmt s(db_, "SELECT job, frame, outputs FROM frames");
    while (sqlite3_step(s.s) == SQLITE_ROW) {
      auto it = index.find(s.text(0));
      if (it == index.end()) continue;
      out[it->second].written_frames.push_back(
          {sqlite3_column_int(s.s, 1), split_lines(s.text(2))});
    }
  }
  {
    Stmt s(db_, "SELECT job, make, digest, size FROM makes");
    while (sqlite3_step(s.s) == SQLITE_ROW) {
      auto it = index.find(s.text(0));
      if (it == index.end()) continue;
      out[it->second].made.push_back(
          {sqlite3_column_int(s.s, 1), BundleEntry{"", s.text(2), sqlite3_column_int64(s.s, 3)}});
    }
  }
  {
    Stmt s(db_, "SELECT job, text FROM warnings ORDER BY rowid");
    while (sqlite3_step(s.s) == SQLITE_ROW) {
      auto it = index.find(s.text(0));
      if (it != index.end()) out[it->second].job.warnings.push_back(s.text(1));
    }
  }
  return out;
}

}  // namespace reyes
