#include "coordinator/job_manager.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>

#include "common/net/names.h"
#include "common/reyes/frame_renderer.h"
#include "coordinator/make_graph.h"
#include "coordinator/pass_graph.h"

namespace reyes {

// Bucket times a frame keeps for spotting stragglers (the median of these).
constexpr size_t kBucketSamples = 4096;

const char* job_state_name(JobState s) {
  switch (s) {
    case JobState::Queued:
      return "queued";
    case JobState::Running:
      return "running";
    case JobState::Done:
      return "done";
    case JobState::Failed:
      return "failed";
    case JobState::Cancelled:
      return "cancelled";
    case JobState::Analysing:
      return "analysing";
  }
  return "?";
}

JobManager::JobManager(SchedulerConfig cfg, JobStore* store, Clock clock, std::string version)
    : cfg_(cfg), store_(store), now_(std::move(clock)), version_(std::move(version)) {
  std::random_device rd;
  next_id_ = (static_cast<unsigned long long>(rd()) << 20) ^
             static_cast<unsigned long long>(now_() * 1000);
}

JobRec* JobManager::find_locked(const std::string& id) {
  for (auto& j : jobs_)
    if (j.id == id) return &j;
  return nullptr;
}

static void apply_overrides(FrameSpec& spec, int bucket_size, const std::string& output_override) {
  if (bucket_size > 0) spec.bucket_w = spec.bucket_h = bucket_size;
  if (output_override.empty()) return;
  // Like `reyes render -o`: the first display goes to this name, its format by extension.
  if (spec.options.displays.empty())
    spec.options.displays.push_back(DisplaySpec{"", "file", "rgba", {}, {}});
  spec.options.displays[0].name = output_override;
  spec.options.displays[0].type = "file";
}

static std::vector<FrameRec> make_frames(std::vector<FrameSpec> specs,
                                         const std::vector<MakeSpec>& makes, int bucket_size,
                                         const std::string& output_override) {
  std::vector<FrameRec> frames;
  std::vector<bool> pass(specs.size());
  for (size_t k = 0; k < specs.size(); ++k) pass[k] = is_pass_frame(makes, static_cast<int>(k));
  for (size_t k = 0; k < specs.size(); ++k) {
    FrameSpec& spec = specs[k];
    // -o names the image, not a pass that a later Make* request reads.
    apply_overrides(spec, bucket_size, pass[k] ? "" : output_override);
    FrameRec f;
    f.spec = std::move(spec);
    for (const PixelRect& r : make_buckets(f.spec.image, f.spec.bucket_w, f.spec.bucket_h)) {
      BucketRec b;
      b.rect = r;
      b.cost = bucket_cost(f.spec.cost, r);
      f.buckets.push_back(std::move(b));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// A finished job's frames: what status and fetch need, no bucket records (a finished job of
// millions of buckets costs nothing after a restart). Without an analysis (an older data
// dir) the written frames' outputs stay fetchable.
static std::vector<MakeRec> make_tasks(std::vector<MakeSpec> specs) {
  std::vector<MakeRec> out(specs.size());
  for (size_t k = 0; k < specs.size(); ++k) out[k].spec = std::move(specs[k]);
  return out;
}

static std::vector<FrameRec> finished_frames(
    std::vector<FrameSpec> specs, const JobRec& j,
    const std::vector<std::pair<int, std::vector<std::string>>>& written) {
  std::vector<FrameRec> frames(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    apply_overrides(specs[i], j.bucket_size, j.output_override);
    frames[i].spec = std::move(specs[i]);
  }
  for (const auto& [f, outs] : written) {
    if (f < 0 || f >= 100000) continue;
    if (f >= (int)frames.size()) frames.resize(f + 1);
    auto& fr = frames[f];
    fr.written = true;
    fr.outputs = outs;
    const auto& s = fr.spec;
    const long long bw = std::max(1, s.bucket_w), bh = std::max(1, s.bucket_h);
    fr.done = static_cast<int>(std::min<long long>(
        ((s.image.width() + bw - 1) / bw) * ((s.image.height() + bh - 1) / bh), 1 << 30));
  }
  return frames;
}

std::string JobManager::submit_analysing(const std::string& name, int priority,
                                         const Manifest& manifest, int bucket_size,
                                         const std::string& output_override) {
  std::lock_guard lock(mu_);
  JobRec j;
  char buf[32];
  std::snprintf(buf, sizeof buf, "j%012llx", (next_id_++) & 0xffffffffffffULL);
  j.id = buf;
  j.name = name;
  j.priority = priority;
  j.seq = next_seq_++;
  j.manifest = manifest;
  j.bucket_size = bucket_size;
  j.output_override = output_override;
  j.started = now_();
  j.state = JobState::Analysing;
  if (store_) store_->insert_job(j);
  jobs_.push_back(std::move(j));
  touch_locked();
  return jobs_.back().id;
}

bool JobManager::analysed(const std::string& job_id, std::vector<FrameSpec> frames,
                          const std::string& error, std::vector<MakeSpec> makes) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j || j->state != JobState::Analysing) return false;  // cancelled meanwhile
  j->frames = make_frames(std::move(frames), makes, j->bucket_size, j->output_override);
  j->makes = make_tasks(std::move(makes));
  j->state = JobState::Queued;
  if (!error.empty()) {
    j->state = JobState::Failed;
    j->error = error;
  } else if (j->frames.empty()) {
    j->state = JobState::Failed;
    j->error = "the scene has no frame to render (no WorldBegin/WorldEnd)";
  }
  if (j->state == JobState::Failed) j->finished = now_();
  log_waits_locked(*j);
  if (store_) store_->insert_job(*j);  // with its bucket rows
  work_added_locked();
  touch_locked();
  return true;
}

std::string JobManager::submit(const std::string& name, int priority, const Manifest& manifest,
                               int bucket_size, std::vector<FrameSpec> frames,
                               const std::string& error, const std::string& output_override,
                               std::vector<MakeSpec> makes) {
  std::string id = submit_analysing(name, priority, manifest, bucket_size, output_override);
  analysed(id, std::move(frames), error, std::move(makes));
  return id;
}

void JobManager::restore_analysing(const JobStore::StoredJob& stored) {
  std::lock_guard lock(mu_);
  JobRec j = stored.job;
  next_seq_ = std::max(next_seq_, j.seq + 1);
  j.state = JobState::Analysing;
  j.frames.clear();
  jobs_.push_back(std::move(j));
  touch_locked();
}

void JobManager::restore(const JobStore::StoredJob& stored, std::vector<FrameSpec> frames,
                         const std::string& error, std::vector<MakeSpec> makes) {
  std::lock_guard lock(mu_);
  JobRec j = stored.job;
  next_seq_ = std::max(next_seq_, j.seq + 1);
  // A job restored as analysing (restore_analysing) is replaced, unless cancelled meanwhile.
  auto old =
      std::find_if(jobs_.begin(), jobs_.end(), [&](const JobRec& r) { return r.id == j.id; });
  if (old != jobs_.end()) {
    if (job_finished(old->state)) return;
    jobs_.erase(old);
  }
  const bool was_analysing = j.state == JobState::Analysing;
  if (was_analysing) j.state = JobState::Queued;
  if (!job_finished(j.state)) {
    j.frames = make_frames(std::move(frames), makes, j.bucket_size, j.output_override);
    j.makes = make_tasks(std::move(makes));
    restore_makes_locked(j, stored);
    for (const auto& b : stored.buckets) {
      if (b.frame < 0 || b.frame >= (int)j.frames.size()) continue;
      auto& fr = j.frames[b.frame];
      if (b.bucket < 0 || b.bucket >= (int)fr.buckets.size()) continue;
      auto& br = fr.buckets[b.bucket];
      br.attempts = b.attempts;
      if (b.state == int(BucketState::Done)) {
        br.state = BucketState::Done;
        br.tile_digest = b.digest;
        ++fr.done;
      }
    }
    for (const auto& [f, outs] : stored.written_frames)
      if (f >= 0 && f < (int)j.frames.size()) {
        j.frames[f].written = true;
        j.frames[f].outputs = outs;
      }
    if (was_analysing && store_) store_->insert_job(j);  // its bucket rows, first written now
    if (!error.empty())
      fail_job_locked(
          j, was_analysing ? error : "scene cannot be loaded again after restart: " + error);
    else if (was_analysing && j.frames.empty())
      fail_job_locked(j, "the scene has no frame to render (no WorldBegin/WorldEnd)");
  } else {
    j.frames = finished_frames(std::move(frames), j, stored.written_frames);
  }
  jobs_.push_back(std::move(j));
  work_added_locked();
  touch_locked();
}

bool JobManager::cancel(const std::string& job_id) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j) return false;
  if (!job_finished(j->state)) {
    j->state = JobState::Cancelled;
    j->finished = now_();
    for (auto it = leases_.begin(); it != leases_.end();)
      it = it->second.job == job_id ? leases_.erase(it) : std::next(it);
    if (store_) store_->update_job(*j);
    touch_locked();
  }
  return true;
}

std::optional<JobRec> JobManager::job(const std::string& id) const {
  std::lock_guard lock(mu_);
  for (const auto& j : jobs_)
    if (j.id == id) return j;
  return std::nullopt;
}

bool JobManager::with_job(const std::string& id,
                          const std::function<void(const JobRec&, int)>& fn) const {
  std::lock_guard lock(mu_);
  for (const auto& j : jobs_)
    if (j.id == id) {
      std::set<std::string> busy;
      for (const auto& [lid, l] : leases_)
        if (l.job == id) busy.insert(l.worker);
      fn(j, static_cast<int>(busy.size()));
      return true;
    }
  return false;
}

std::optional<PixelRect> JobManager::bucket_rect(const std::string& id, int frame,
                                                 int bucket) const {
  std::lock_guard lock(mu_);
  for (const auto& j : jobs_)
    if (j.id == id) {
      if (frame < 0 || frame >= (int)j.frames.size()) return std::nullopt;
      const auto& b = j.frames[frame].buckets;
      if (bucket < 0 || bucket >= (int)b.size()) return std::nullopt;
      return b[bucket].rect;
    }
  return std::nullopt;
}

std::vector<JobRec> JobManager::jobs() const {
  std::lock_guard lock(mu_);
  return jobs_;
}

void JobManager::set_warnings(const std::string& job_id, std::vector<std::string> warnings) {
  std::lock_guard lock(mu_);
  if (JobRec* j = find_locked(job_id)) {
    // The scene's first; run-time ones the job already has (restored before its analysis
    // came back) stay after them.
    for (std::string& w : j->warnings)
      if (std::find(warnings.begin(), warnings.end(), w) == warnings.end())
        warnings.push_back(std::move(w));
    j->warnings = std::move(warnings);
    touch_locked();
  }
}

void JobManager::add_warnings(const std::string& job_id, const std::vector<std::string>& warnings) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j) return;
  std::vector<std::string> added;
  for (const std::string& w : warnings) {
    if (j->warnings.size() >= kMaxJobWarnings) break;
    std::string cut = w.substr(0, kMaxWarningBytes);
    if (std::find(j->warnings.begin(), j->warnings.end(), cut) != j->warnings.end()) continue;
    j->warnings.push_back(cut);
    added.push_back(std::move(cut));
  }
  if (added.empty()) return;
  if (store_) store_->add_warnings(job_id, added);
  touch_locked();
}

int JobManager::workers_busy(const std::string& job_id) const {
  std::lock_guard lock(mu_);
  std::set<std::string> w;
  for (const auto& [id, l] : leases_)
    if (l.job == job_id) w.insert(l.worker);
  return static_cast<int>(w.size());
}

std::string JobManager::register_worker(const std::string& name, const std::string& version,
                                        int cores, std::string* error) {
  if (version != version_) {
    if (error)
      *error = "worker version \"" + version + "\" does not match coordinator version \"" +
               version_ + "\"; run the same release on both";
    return "";
  }
  std::lock_guard lock(mu_);
  char buf[32];
  std::snprintf(buf, sizeof buf, "w%012llx", (next_id_++) & 0xffffffffffffULL);
  WorkerRec w{buf, name, std::max(1, cores), now_(), false};
  workers_[w.id] = w;
  touch_locked();
  spdlog::info("event=worker_registered worker={} name=\"{}\" cores={}", w.id, log_escape(name),
               w.cores);
  return w.id;
}

std::optional<LeaseGrant> JobManager::lease(const std::string& worker_id, int max_buckets,
                                            bool* unknown_worker) {
  std::lock_guard lock(mu_);
  auto wit = workers_.find(worker_id);
  if (wit == workers_.end()) {
    if (unknown_worker) *unknown_worker = true;
    return std::nullopt;
  }
  wit->second.last_seen = now_();
  const bool alone = workers_.size() <= 1;
  max_buckets = std::clamp(max_buckets, 1, cfg_.max_buckets_per_lease);
  // Highest priority first, then the oldest job.
  std::vector<JobRec*> order;
  for (auto& j : jobs_)
    if (!job_finished(j.state)) order.push_back(&j);
  std::sort(order.begin(), order.end(), [](const JobRec* a, const JobRec* b) {
    return a->priority != b->priority ? a->priority > b->priority : a->seq < b->seq;
  });
  for (JobRec* j : order) {
    if (j->worker_failures[worker_id] >= cfg_.max_worker_failures && !alone) continue;
    if (auto g = lease_make_locked(worker_id, *j, alone)) return g;
    for (size_t f = 0; f < j->frames.size(); ++f) {
      auto& fr = j->frames[f];
      if (!frame_makes_ready(*j, static_cast<int>(f))) continue;  // waits for its maps
      auto eligible = [&](const BucketRec& b) {
        return b.state == BucketState::Pending && (alone || !b.tried_by.count(worker_id));
      };
      const size_t first = first_to_lease(*j, f, eligible);
      if (first == fr.buckets.size()) continue;
      // A run of adjacent pending buckets (row order), so the worker can share grids.
      LeaseRec lease = new_lease_locked(worker_id, *j, static_cast<int>(f));
      for (size_t k = first; k < fr.buckets.size() && (int)lease.buckets.size() < max_buckets;
           ++k) {
        if (!eligible(fr.buckets[k])) break;
        fr.buckets[k].state = BucketState::Leased;
        fr.buckets[k].lease_id = lease.id;
        lease.buckets.push_back(static_cast<int>(k));
      }
      return grant_locked(*j, std::move(lease));
    }
  }
  return speculate_locked(worker_id, order);
}

// The eligible bucket to lease first: the one that will take longest, so that a frame's
// last buckets are its cheap ones. Its measured time in the frame before (the same
// buckets), else the scene's estimate; ties (and --bucket-order row) go in row order.
size_t JobManager::first_to_lease(const JobRec& j, size_t f,
                                  const std::function<bool(const BucketRec&)>& eligible) const {
  const std::vector<BucketRec>& b = j.frames[f].buckets;
  const std::vector<BucketRec>* before =
      f > 0 && j.frames[f - 1].buckets.size() == b.size() ? &j.frames[f - 1].buckets : nullptr;
  auto key = [&](size_t k) -> double {
    if (before && (*before)[k].seconds >= 0) return 1e9 + (*before)[k].seconds;  // measured first
    return b[k].cost;
  };
  size_t best = b.size();
  for (size_t k = 0; k < b.size(); ++k) {
    if (!eligible(b[k])) continue;
    if (!cfg_.cost_order) return k;
    if (best == b.size() || key(k) > key(best)) best = k;
  }
  return best;
}

LeaseRec JobManager::new_lease_locked(const std::string& worker_id, const JobRec& job, int frame) {
  LeaseRec lease;
  char buf[32];
  std::snprintf(buf, sizeof buf, "l%012llx", (next_id_++) & 0xffffffffffffULL);
  lease.id = buf;
  lease.worker = worker_id;
  lease.job = job.id;
  lease.frame = frame;
  lease.deadline = now_() + cfg_.lease_seconds;
  lease.progress = now_();
  return lease;
}

LeaseGrant JobManager::grant_locked(JobRec& j, LeaseRec lease) {
  if (j.state == JobState::Queued) {
    j.state = JobState::Running;
    if (store_) store_->update_job(j);
  }
  LeaseGrant g;
  g.lease_id = lease.id;
  g.job_id = j.id;
  g.frame = lease.frame;
  g.make = lease.make;
  g.deadline = lease.deadline;
  if (lease.make >= 0) {
    g.manifest = make_manifest(j, j.makes[lease.make]);
    g.make_output = j.makes[lease.make].spec.output;
  } else {
    const FrameRec& fr = j.frames[lease.frame];
    for (int k : lease.buckets) g.buckets.push_back({k, fr.buckets[k].rect});
    g.manifest = frame_manifest(j, lease.frame);
    g.bucket_size = fr.spec.bucket_w;
    g.bucket_h = fr.spec.bucket_h;
  }
  leases_[lease.id] = std::move(lease);
  touch_locked();
  return g;
}

// Nothing is pending: the first bucket of a lease that has made no progress for far longer
// than the frame's buckets take (a straggler: a slow, stopped or overloaded worker that still
// heartbeats) goes to this idle worker too. Whichever tile comes first is kept; the other is
// checked against it as any duplicate.
std::optional<LeaseGrant> JobManager::speculate_locked(const std::string& worker_id,
                                                       const std::vector<JobRec*>& order) {
  const double t = now_();
  for (JobRec* j : order) {
    if (j->worker_failures[worker_id] >= cfg_.max_worker_failures) continue;  // kept off it
    if (auto g = speculate_make_locked(worker_id, *j)) return g;
    if (cfg_.speculate_factor <= 0) continue;
    for (size_t f = 0; f < j->frames.size(); ++f) {
      FrameRec& fr = j->frames[f];
      if (fr.bucket_seconds.empty()) continue;  // no measure of this frame's buckets yet
      std::vector<double> secs = fr.bucket_seconds;
      std::nth_element(secs.begin(), secs.begin() + secs.size() / 2, secs.end());
      const double wait =
          std::max(cfg_.speculate_min_seconds, cfg_.speculate_factor * secs[secs.size() / 2]);
      for (size_t k = 0; k < fr.buckets.size(); ++k) {
        BucketRec& b = fr.buckets[k];
        if (b.state != BucketState::Leased || !b.backup_lease_id.empty() ||
            b.tried_by.count(worker_id))
          continue;
        auto lit = leases_.find(b.lease_id);
        if (lit == leases_.end() || lit->second.worker == worker_id ||
            t - lit->second.progress < wait)
          continue;
        LeaseRec backup = new_lease_locked(worker_id, *j, static_cast<int>(f));
        backup.buckets = {static_cast<int>(k)};
        b.backup_lease_id = backup.id;
        spdlog::info(
            "event=speculative_lease job={} frame={} bucket={} worker={} straggler={} "
            "idle_s={:.1f}",
            j->id, fr.spec.number, k, worker_id, lit->second.worker, t - lit->second.progress);
        ++speculative_leases_;
        return grant_locked(*j, std::move(backup));
      }
    }
  }
  return std::nullopt;
}

std::vector<std::string> JobManager::heartbeat(const std::string& worker_id,
                                               const std::vector<std::string>& lease_ids,
                                               bool* unknown_worker) {
  std::lock_guard lock(mu_);
  std::vector<std::string> cancelled;
  auto wit = workers_.find(worker_id);
  if (wit == workers_.end()) {
    if (unknown_worker) *unknown_worker = true;
    return lease_ids;
  }
  wit->second.last_seen = now_();
  for (const auto& id : lease_ids) {
    auto it = leases_.find(id);
    if (it == leases_.end() || it->second.worker != worker_id) {
      cancelled.push_back(id);
      continue;
    }
    it->second.deadline = now_() + cfg_.lease_seconds;
  }
  return cancelled;
}

bool LeaseRec::holds(const std::string& worker_id, const std::string& job_id, int frame_index,
                     int bucket) const {
  return worker == worker_id && job == job_id && frame == frame_index &&
         std::find(buckets.begin(), buckets.end(), bucket) != buckets.end();
}

void JobManager::release_lease_locked(const LeaseRec& lease, bool count_attempt, bool avoid) {
  JobRec* j = find_locked(lease.job);
  if (!j || job_finished(j->state)) return;
  work_added_locked();
  if (lease.make >= 0) return release_make_locked(*j, lease, count_attempt, avoid);
  auto& fr = j->frames[lease.frame];
  for (int k : lease.buckets) {
    auto& b = fr.buckets[k];
    if (release_task(b, lease.id, lease.worker, avoid) != Released::Pending || !count_attempt)
      continue;
    ++b.attempts;
    if (store_) store_->set_bucket_attempts(j->id, lease.frame, k, b.attempts);
    if (b.attempts >= cfg_.max_attempts) {
      fail_job_locked(*j, "bucket " + std::to_string(k) + " of frame " +
                              std::to_string(fr.spec.number) + " failed " +
                              std::to_string(b.attempts) + " times (limit " +
                              std::to_string(cfg_.max_attempts) + ")");
      return;
    }
  }
}

const LeaseRec* JobManager::tile_lease_locked(const std::string& worker_id,
                                              const std::string& lease_id,
                                              const std::string& job_id, int frame,
                                              int bucket) const {
  if (!workers_.count(worker_id)) return nullptr;
  for (const auto* m : {&leases_, &ended_}) {
    auto it = m->find(lease_id);
    if (it != m->end() && it->second.holds(worker_id, job_id, frame, bucket)) return &it->second;
  }
  return nullptr;
}

bool JobManager::lease_open_locked(const LeaseRec& lease) const {
  for (const auto& j : jobs_) {
    if (j.id != lease.job) continue;
    if (lease.make >= 0)
      return !job_finished(j.state) && lease.make < (int)j.makes.size() &&
             j.makes[lease.make].state == BucketState::Leased &&
             j.makes[lease.make].lease_id == lease.id;
    if (job_finished(j.state) || lease.frame >= (int)j.frames.size()) return false;
    const auto& buckets = j.frames[lease.frame].buckets;
    for (int k : lease.buckets)
      if (buckets[k].state == BucketState::Leased &&
          (buckets[k].lease_id == lease.id || buckets[k].backup_lease_id == lease.id))
        return true;
    return false;
  }
  return false;
}

std::map<std::string, LeaseRec>::iterator JobManager::end_lease_locked(
    std::map<std::string, LeaseRec>::iterator it) {
  LeaseRec& l = ended_[it->first];
  l = std::move(it->second);
  l.ended = now_();
  ended_order_.push_back(it->first);
  return leases_.erase(it);
}

void JobManager::prune_ended_locked(double t) {
  // Late tiles are recognised for a while after their lease ended; the map stays bounded.
  constexpr size_t kMaxEnded = 100000;
  const double keep = std::max(60.0, 6 * cfg_.lease_seconds);
  // In the order they ended, so a long-lived lease does not hold later ones past the window.
  while (!ended_order_.empty()) {
    auto it = ended_.find(ended_order_.front());
    if (it != ended_.end() && ended_.size() <= kMaxEnded && it->second.ended >= t - keep) break;
    if (it != ended_.end()) ended_.erase(it);
    ended_order_.pop_front();
  }
}

bool JobManager::may_deliver(const std::string& worker_id, const std::string& lease_id,
                             const std::string& job_id, int frame, int bucket) const {
  std::lock_guard lock(mu_);
  return tile_lease_locked(worker_id, lease_id, job_id, frame, bucket) != nullptr;
}

// A second result for finished work (a tile, a make task's map): the same digest is fine,
// another marks the worker suspect.
CompleteResult JobManager::duplicate_locked(const JobRec& j, const std::string& what,
                                            const std::string& which, const std::string& stored,
                                            const std::string& worker_id,
                                            const std::string& digest) {
  CompleteResult r;
  if (stored == digest) {
    r.reason = "duplicate " + what + " (identical)";
    return r;
  }
  spdlog::error(
      "event={}_mismatch job={} {} worker={} digest={} stored={} (the worker is marked suspect)",
      what, j.id, which, worker_id, digest, stored);
  if (auto w = workers_.find(worker_id); w != workers_.end()) w->second.suspect = true;
  r.reason = "duplicate " + what + " differs from the stored one";
  return r;
}

CompleteResult JobManager::complete(const std::string& worker_id, const std::string& lease_id,
                                    const std::string& job_id, int frame, int bucket,
                                    const std::string& digest, const RenderCounters& counters) {
  return complete_all({{worker_id, lease_id, job_id, frame, bucket, digest, counters}}).front();
}

std::vector<CompleteResult> JobManager::complete_all(const std::vector<TileDelivery>& tiles,
                                                     const OnAccepted& accepted) {
  std::lock_guard lock(mu_);
  std::vector<CompleteResult> out;
  std::vector<JobStore::DoneBucket> done;
  for (size_t i = 0; i < tiles.size(); ++i) {
    out.push_back(complete_locked(tiles[i], done));
    if (out.back().accepted && accepted)
      accepted(i, find_locked(tiles[i].job_id)->frames[tiles[i].frame].spec);
  }
  if (store_ && !done.empty()) store_->set_buckets_done(done);
  return out;
}

CompleteResult JobManager::complete_locked(const TileDelivery& t,
                                           std::vector<JobStore::DoneBucket>& done) {
  const std::string &worker_id = t.worker_id, &lease_id = t.lease_id, &job_id = t.job_id;
  const int frame = t.frame, bucket = t.bucket;
  const std::string& digest = t.tile_digest;
  const RenderCounters& counters = t.counters;
  CompleteResult r;
  JobRec* j = find_locked(job_id);
  if (!j) {
    r.reason = "unknown job";
    return r;
  }
  if (job_finished(j->state)) {
    r.reason = std::string("job is ") + job_state_name(j->state);
    return r;
  }
  if (frame < 0 || frame >= (int)j->frames.size() || bucket < 0 ||
      bucket >= (int)j->frames[frame].buckets.size()) {
    r.reason = "no such bucket";
    return r;
  }
  if (!tile_lease_locked(worker_id, lease_id, job_id, frame, bucket)) {
    r.reason = "this worker holds no lease of this bucket";
    return r;
  }
  workers_[worker_id].last_seen = now_();
  auto& fr = j->frames[frame];
  auto& b = fr.buckets[bucket];
  if (b.state == BucketState::Done)
    return duplicate_locked(*j, "tile", "bucket=" + std::to_string(bucket), b.tile_digest,
                            worker_id, digest);
  // A late tile on an ended lease is fine while the bucket is still open: first one wins.
  b.state = BucketState::Done;
  b.tile_digest = digest;
  const std::string other = b.lease_id == lease_id ? b.backup_lease_id : b.lease_id;
  b.lease_id.clear();
  b.backup_lease_id.clear();
  ++fr.done;
  j->counters.add(counters);  // the first tile of a bucket only: a duplicate returned above
  if (auto lit = leases_.find(lease_id); lit != leases_.end()) {
    // The most recent kBucketSamples bucket times (bounded memory on huge frames).
    const double took = now_() - lit->second.progress;
    b.seconds = static_cast<float>(took);
    if (fr.bucket_seconds.size() < kBucketSamples)
      fr.bucket_seconds.push_back(took);
    else
      fr.bucket_seconds[static_cast<size_t>(fr.done) % kBucketSamples] = took;
    lit->second.progress = now_();
    lit->second.deadline = now_() + cfg_.lease_seconds;  // delivering: alive
    if (!lease_open_locked(lit->second)) end_lease_locked(lit);
  }
  // The bucket's other lease (a straggler or its backup) may hold nothing open now.
  if (auto oit = leases_.find(other);
      !other.empty() && oit != leases_.end() && !lease_open_locked(oit->second))
    end_lease_locked(oit);
  done.push_back({job_id, frame, bucket, digest});
  r.accepted = true;
  r.frame_complete = fr.done == (int)fr.buckets.size();
  if (r.frame_complete) ++frames_completed_;
  touch_locked();
  return r;
}

bool JobManager::scene_failure_confirmed_locked(JobRec& j, const std::string& worker_id,
                                                const std::string& message) {
  int reports = ++j.scene_reports[worker_id];
  if (j.scene_reports.size() < 2 && (workers_.size() > 1 || reports < 2)) return false;
  fail_job_locked(j, message);
  return true;
}

std::map<std::string, LeaseRec>::iterator JobManager::live_lease_locked(
    const std::string& worker_id, const std::string& lease_id, const std::string& job_id) {
  auto it = leases_.find(lease_id);
  if (!workers_.count(worker_id) || it == leases_.end() || it->second.worker != worker_id ||
      it->second.job != job_id)
    return leases_.end();
  return it;
}

std::string JobManager::fail(const std::string& worker_id, const std::string& lease_id,
                             const std::string& job_id, int frame, const std::vector<int>& buckets,
                             bool scene_error, const std::string& message) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j) return "unknown job";
  if (job_finished(j->state)) return "";
  auto it = live_lease_locked(worker_id, lease_id, job_id);
  if (it == leases_.end() || it->second.frame != frame || it->second.make >= 0)
    return "this worker holds no live lease for this job and frame";
  for (int k : buckets)
    if (!it->second.holds(worker_id, job_id, frame, k))
      return "bucket " + std::to_string(k) + " is not in the lease";
  LeaseRec part = it->second;
  part.buckets = buckets;
  if (scene_error && scene_failure_confirmed_locked(*j, worker_id, message)) return "";
  // A scene failure waits for a second opinion (info); a worker's own failure is a warning.
  spdlog::log(scene_error ? spdlog::level::info : spdlog::level::warn,
              "event=buckets_failed worker={} buckets={} job={} scene={} error=\"{}\"", worker_id,
              buckets.size(), job_id, scene_error, log_escape(message, 1000));
  if (!scene_error) j->worker_failures[worker_id] += static_cast<int>(buckets.size());
  release_lease_locked(part, !scene_error, true);
  it = leases_.find(lease_id);  // the job may have failed, ending its leases
  if (it != leases_.end() && !lease_open_locked(it->second)) end_lease_locked(it);
  touch_locked();
  return "";
}

void JobManager::fail_job(const std::string& job_id, const std::string& error) {
  std::lock_guard lock(mu_);
  if (JobRec* j = find_locked(job_id)) fail_job_locked(*j, error);
}

void JobManager::fail_job_locked(JobRec& j, const std::string& error) {
  if (job_finished(j.state)) return;
  j.state = JobState::Failed;
  j.error = error;
  j.finished = now_();
  for (auto it = leases_.begin(); it != leases_.end();)
    it = it->second.job == j.id ? leases_.erase(it) : std::next(it);
  if (store_) store_->update_job(j);
  spdlog::error("event=job_failed job={} error=\"{}\"", j.id, log_escape(error, 1000));
  touch_locked();
}

void JobManager::finish_if_done_locked(JobRec& j) {
  if (job_finished(j.state)) return;
  for (const auto& f : j.frames)
    if (!f.written) return;
  j.state = JobState::Done;
  j.finished = now_();
  if (store_) store_->update_job(j);
  touch_locked();
}

void JobManager::frame_written(const std::string& job_id, int frame,
                               const std::vector<std::string>& outputs,
                               std::map<std::string, BundleEntry> produced) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j || frame < 0 || frame >= (int)j->frames.size()) return;
  j->frames[frame].written = true;
  j->frames[frame].outputs = outputs;
  j->frames[frame].produced = std::move(produced);
  for (size_t k = 0; k < j->makes.size(); ++k)
    for (const auto& in : j->makes[k].spec.pass_inputs)
      if (in.first == frame)
        spdlog::info("event=pass_ready job={} frame={} pass=\"{}\" waiting_make={} ready={}",
                     job_id, j->frames[frame].spec.number, log_escape(in.second), k,
                     make_inputs_ready(*j, j->makes[k]));
  if (store_) store_->set_frame_written(job_id, frame, outputs);
  finish_if_done_locked(*j);
  work_added_locked();  // make tasks and frames that read this frame's images
  touch_locked();
}

std::vector<std::pair<std::string, int>> JobManager::passes_to_publish() const {
  std::lock_guard lock(mu_);
  std::vector<std::pair<std::string, int>> out;
  for (const JobRec& j : jobs_) {
    if (job_finished(j.state)) continue;
    for (size_t f = 0; f < j.frames.size(); ++f)
      if (j.frames[f].written && j.frames[f].produced.empty() &&
          is_pass_frame(j, static_cast<int>(f)))
        out.push_back({j.id, static_cast<int>(f)});
  }
  return out;
}

void JobManager::set_produced(const std::string& job_id, int frame,
                              std::map<std::string, BundleEntry> produced) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (j && frame >= 0 && frame < (int)j->frames.size())
    j->frames[frame].produced = std::move(produced);
  work_added_locked();  // frames that read the pass
}

int JobManager::expire() {
  std::lock_guard lock(mu_);
  const double t = now_();
  // Collected first: releasing may fail a job, which ends every lease of it.
  std::vector<LeaseRec> expired;
  for (auto it = leases_.begin(); it != leases_.end();) {
    if (it->second.deadline >= t) {
      ++it;
      continue;
    }
    spdlog::warn("event=lease_expired lease={} worker={} buckets={} make={} (back to the queue)",
                 it->first, it->second.worker, it->second.buckets.size(), it->second.make);
    expired.push_back(it->second);
    it = end_lease_locked(it);
  }
  for (const auto& l : expired) release_lease_locked(l, true, true);
  leases_expired_total_ += static_cast<long long>(expired.size());
  prune_ended_locked(t);
  for (auto it = workers_.begin(); it != workers_.end();)
    it = (t - it->second.last_seen > cfg_.worker_timeout_seconds) ? workers_.erase(it)
                                                                  : std::next(it);
  if (!expired.empty()) touch_locked();
  return static_cast<int>(expired.size());
}

long long JobManager::leases_expired_total() const {
  std::lock_guard lock(mu_);
  return leases_expired_total_;
}

long long JobManager::speculative_leases_total() const {
  std::lock_guard lock(mu_);
  return speculative_leases_;
}

std::vector<std::pair<std::string, int>> JobManager::frames_to_write() const {
  std::lock_guard lock(mu_);
  std::vector<std::pair<std::string, int>> out;
  for (const auto& j : jobs_) {
    if (job_finished(j.state)) continue;
    for (size_t f = 0; f < j.frames.size(); ++f)
      if (!j.frames[f].written && j.frames[f].done == (int)j.frames[f].buckets.size())
        out.push_back({j.id, static_cast<int>(f)});
  }
  return out;
}

unsigned long long JobManager::generation() const {
  std::lock_guard lock(mu_);
  return generation_;
}

unsigned long long JobManager::wait_moved(const unsigned long long& counter,
                                          unsigned long long seen,
                                          std::chrono::milliseconds max) const {
  std::unique_lock lock(mu_);
  changed_.wait_for(lock, max, [&] { return counter != seen || waits_stopped_; });
  return counter;
}

unsigned long long JobManager::wait_change(unsigned long long seen,
                                           std::chrono::milliseconds max) const {
  return wait_moved(generation_, seen, max);
}

unsigned long long JobManager::wait_frame_complete(unsigned long long seen,
                                                   std::chrono::milliseconds max) const {
  return wait_moved(frames_completed_, seen, max);
}

unsigned long long JobManager::work_added() const {
  std::lock_guard lock(mu_);
  return work_added_;
}

void JobManager::wait_work(unsigned long long seen, std::chrono::milliseconds max) const {
  wait_moved(work_added_, seen, max);
}

void JobManager::stop_waits() {
  std::lock_guard lock(mu_);
  waits_stopped_ = true;
  changed_.notify_all();
}

size_t JobManager::live_workers() const {
  std::lock_guard lock(mu_);
  return workers_.size();
}

std::vector<WorkerRec> JobManager::workers() const {
  std::lock_guard lock(mu_);
  std::vector<WorkerRec> out;
  for (const auto& [id, w] : workers_) out.push_back(w);
  return out;
}

size_t JobManager::active_leases() const {
  std::lock_guard lock(mu_);
  return leases_.size();
}

bool JobManager::worker_suspect(const std::string& worker_id) const {
  std::lock_guard lock(mu_);
  auto it = workers_.find(worker_id);
  return it != workers_.end() && it->second.suspect;
}

}  // namespace reyes
