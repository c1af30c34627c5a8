// The job manager's make tasks: each Make* request of a job's scene runs once, on one worker,
// under a lease that is heartbeated, expires and is retried as a lease of buckets is. The
// frames after it wait for its file (make_graph).
#include <spdlog/spdlog.h>

#include "common/net/names.h"
#include "coordinator/job_manager.h"
#include "coordinator/make_graph.h"

namespace reyes {

namespace {

// True while a frame or a task still needs task `k`'s file: after a restart the frames
// that waited for it may all be done already.
bool make_needed(const JobRec& j, size_t k) {
  for (size_t f = 0; f < j.frames.size(); ++f) {
    const FrameRec& fr = j.frames[f];
    if (frame_waits_for(j.makes[k].spec, static_cast<int>(f)) && !fr.written &&
        fr.done < fr.bucket_total())
      return true;
  }
  for (const MakeRec& m : j.makes)
    for (int in : m.spec.make_inputs)
      if (in == static_cast<int>(k) && m.state != BucketState::Done) return true;
  return false;
}

}  // namespace

void JobManager::restore_makes_locked(JobRec& j, const JobStore::StoredJob& stored) {
  for (const auto& [k, made] : stored.made) {
    if (k < 0 || k >= static_cast<int>(j.makes.size())) continue;
    MakeRec& m = j.makes[k];
    m.state = BucketState::Done;
    m.made = made;
    m.made.path = m.spec.output;
    m.runs = 1;
  }
}

void JobManager::log_waits_locked(const JobRec& j) const {
  for (size_t k = 0; k < j.makes.size(); ++k) {
    const MakeSpec& m = j.makes[k].spec;
    for (const auto& [from, name] : m.pass_inputs)
      spdlog::info("event=make_waits job={} make={} request={} pass=\"{}\" pass_frame={}", j.id, k,
                   m.request, log_escape(name), j.frames[from].spec.number);
    int first = -1, waiting = 0;
    for (size_t f = j.frames.size(); f-- > 0;)
      if (frame_waits_for(m, static_cast<int>(f))) first = static_cast<int>(f), ++waiting;
    if (first >= 0)
      spdlog::info("event=frame_waits job={} frame={} make={} map=\"{}\" frames_waiting={}", j.id,
                   j.frames[first].spec.number, k, log_escape(m.output), waiting);
  }
}

std::optional<LeaseGrant> JobManager::lease_make_locked(const std::string& worker_id, JobRec& j,
                                                        bool alone) {
  for (size_t k = 0; k < j.makes.size(); ++k) {
    MakeRec& m = j.makes[k];
    if (m.state != BucketState::Pending || (!alone && m.tried_by.count(worker_id)) ||
        !make_inputs_ready(j, m) || !make_needed(j, k))
      continue;
    LeaseRec lease = new_lease_locked(worker_id, j, -1);
    lease.make = static_cast<int>(k);
    m.state = BucketState::Leased;
    m.lease_id = lease.id;
    spdlog::info("event=make_leased job={} make={} request={} map=\"{}\" worker={} attempts={}",
                 j.id, k, m.spec.request, log_escape(m.spec.output), worker_id, m.attempts);
    return grant_locked(j, std::move(lease));
  }
  return std::nullopt;
}

// Nothing is pending: a make task whose lease has run `speculate_make_seconds` on another
// worker (hung while its heartbeats go on, or just slow) goes to this idle one too.
std::optional<LeaseGrant> JobManager::speculate_make_locked(const std::string& worker_id,
                                                            JobRec& j) {
  if (cfg_.speculate_make_seconds <= 0) return std::nullopt;
  const double t = now_();
  for (size_t k = 0; k < j.makes.size(); ++k) {
    MakeRec& m = j.makes[k];
    if (m.state != BucketState::Leased || !m.backup_lease_id.empty() || m.tried_by.count(worker_id))
      continue;
    auto lit = leases_.find(m.lease_id);
    if (lit == leases_.end() || lit->second.worker == worker_id ||
        t - lit->second.progress < cfg_.speculate_make_seconds)
      continue;
    LeaseRec backup = new_lease_locked(worker_id, j, -1);
    backup.make = static_cast<int>(k);
    m.backup_lease_id = backup.id;
    m.speculated = true;
    spdlog::info(
        "event=speculative_make_lease job={} make={} request={} worker={} straggler={} "
        "running_s={:.1f}",
        j.id, k, m.spec.request, worker_id, lit->second.worker, t - lit->second.progress);
    ++speculative_leases_;
    return grant_locked(j, std::move(backup));
  }
  return std::nullopt;
}

const LeaseRec* JobManager::make_lease_locked(const std::string& worker_id,
                                              const std::string& lease_id,
                                              const std::string& job_id, int make) const {
  if (!workers_.count(worker_id) || make < 0) return nullptr;
  for (const auto* leases : {&leases_, &ended_}) {
    auto it = leases->find(lease_id);
    if (it != leases->end() && it->second.worker == worker_id && it->second.job == job_id &&
        it->second.make == make)
      return &it->second;
  }
  return nullptr;
}

bool JobManager::may_make(const std::string& worker_id, const std::string& lease_id,
                          const std::string& job_id, int make) const {
  std::lock_guard lock(mu_);
  return make_lease_locked(worker_id, lease_id, job_id, make) != nullptr;
}

CompleteResult JobManager::complete_make(const std::string& worker_id, const std::string& lease_id,
                                         const std::string& job_id, int make,
                                         const BundleEntry& made) {
  std::lock_guard lock(mu_);
  CompleteResult r;
  JobRec* j = find_locked(job_id);
  if (!j || job_finished(j->state) || make < 0 || make >= static_cast<int>(j->makes.size())) {
    r.reason = !j                       ? "unknown job"
               : job_finished(j->state) ? "the job is finished"
                                        : "no such make task";
    return r;
  }
  if (!make_lease_locked(worker_id, lease_id, job_id, make)) {
    r.reason = "this worker holds no lease of this make task";
    return r;
  }
  workers_[worker_id].last_seen = now_();
  MakeRec& m = j->makes[make];
  if (m.state == BucketState::Done && m.speculated && m.made.digest != made.digest) {
    // Made twice on purpose: maketx's bytes differ between makings (the padding of edge
    // tiles), so a different map is no sign of a forger here. The first is kept.
    spdlog::info("event=map_made_twice job={} make={} worker={} (the first map is kept)", job_id,
                 make, worker_id);
    r.reason = "duplicate map (the task ran twice; the first map is kept)";
    return r;
  }
  if (m.state == BucketState::Done)
    return duplicate_locked(*j, "map", "make=" + std::to_string(make), m.made.digest, worker_id,
                            made.digest);
  // A late file on an expired lease is fine while the task is open: the first one wins, and
  // the lease that holds it now is ended (cancelled at its worker's next heartbeat).
  const std::string other = m.lease_id, backup = m.backup_lease_id;
  m.state = BucketState::Done;
  m.made = made;
  m.made.path = m.spec.output;
  ++m.runs;
  m.lease_id.clear();
  m.backup_lease_id.clear();
  if (store_) store_->set_make_done(job_id, make, made.digest, made.size);
  for (const std::string& id : {lease_id, other, backup})
    if (auto it = leases_.find(id); !id.empty() && it != leases_.end()) end_lease_locked(it);
  spdlog::info("event=make_done job={} make={} request={} map=\"{}\" worker={} bytes={} digest={}",
               job_id, make, m.spec.request, log_escape(m.spec.output), worker_id, made.size,
               made.digest);
  r.accepted = true;
  work_added_locked();  // frames that waited for the map
  touch_locked();
  return r;
}

std::string JobManager::fail_make(const std::string& worker_id, const std::string& lease_id,
                                  const std::string& job_id, int make, bool scene_error,
                                  const std::string& message) {
  std::lock_guard lock(mu_);
  JobRec* j = find_locked(job_id);
  if (!j) return "unknown job";
  if (job_finished(j->state)) return "";
  auto it = live_lease_locked(worker_id, lease_id, job_id);
  if (it == leases_.end() || make < 0 || it->second.make != make)
    return "this worker holds no live lease of this make task";
  if (scene_error && scene_failure_confirmed_locked(*j, worker_id, message)) return "";
  spdlog::log(scene_error ? spdlog::level::info : spdlog::level::warn,
              "event=make_failed job={} make={} worker={} scene={} error=\"{}\"", job_id, make,
              worker_id, scene_error, log_escape(message, 1000));
  if (!scene_error) ++j->worker_failures[worker_id];
  const LeaseRec lease = it->second;
  release_make_locked(*j, lease, !scene_error, true);
  if (it = leases_.find(lease_id); it != leases_.end()) end_lease_locked(it);
  touch_locked();
  return "";
}

void JobManager::release_make_locked(JobRec& j, const LeaseRec& lease, bool count_attempt,
                                     bool avoid) {
  if (lease.make >= static_cast<int>(j.makes.size())) return;
  MakeRec& m = j.makes[lease.make];
  if (release_task(m, lease.id, lease.worker, avoid) != Released::Pending || !count_attempt ||
      ++m.attempts < cfg_.max_attempts)
    return;
  fail_job_locked(j, m.spec.where + ": " + m.spec.request + " failed " +
                         std::to_string(m.attempts) + " times on the farm (limit " +
                         std::to_string(cfg_.max_attempts) + ")");
}

}  // namespace reyes
