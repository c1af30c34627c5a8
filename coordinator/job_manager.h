#pragma once
// The coordinator's pure logic: jobs, bucket states, leases, workers and the scheduling
// policy. Thread-safe (one mutex); no I/O except through the JobStore it is given, so it
// can be tested with an injected clock.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/job_store.h"
#include "coordinator/job_types.h"

namespace reyes {

struct SchedulerConfig {
  double lease_seconds = 10.0;           // a lease expires without heartbeats after this
  double worker_timeout_seconds = 15.0;  // a silent worker is forgotten after this
  int max_attempts = 4;                  // tries of one bucket before the job fails
  int max_worker_failures = 3;           // failures of one worker on one job before it is kept off
  int max_buckets_per_lease = 32;
  // Speculative re-execution: with nothing pending, a bucket whose lease has made no progress
  // for `speculate_factor` times the frame's median bucket time (and at least
  // `speculate_min_seconds`) is leased again to an idle worker. 0 turns it off.
  double speculate_factor = 4.0;
  double speculate_min_seconds = 2.0;
  // The same for a make task whose lease has run this long (its size is not known in
  // advance, so a fixed bound well past what a Make* takes). 0 turns it off.
  double speculate_make_seconds = 300.0;
  // Lease a frame's most expensive buckets first (estimated, then measured); false: row order.
  bool cost_order = true;
};

struct CompleteResult {
  bool accepted = false;
  std::string reason;
  bool frame_complete = false;  // this tile finished its frame
};

// A tile the coordinator has stored, to be recorded.
struct TileDelivery {
  std::string worker_id, lease_id, job_id;
  int frame = 0, bucket = 0;
  std::string tile_digest;
  RenderCounters counters;
};

class JobManager {
 public:
  using Clock = std::function<double()>;
  JobManager(SchedulerConfig cfg, JobStore* store, Clock clock, std::string version);

  // A submitted job whose scene is still being analysed: stored, listed, never leased.
  std::string submit_analysing(const std::string& name, int priority, const Manifest& manifest,
                               int bucket_size, const std::string& output_override = "");
  // The analysis of a submitted job ended: it gets its frames, or fails with `error`.
  // False when the job is gone or no longer analysing (cancelled meanwhile).
  // `makes`: the scene's Make* requests, each a make task run once for the job.
  bool analysed(const std::string& job_id, std::vector<FrameSpec> frames, const std::string& error,
                std::vector<MakeSpec> makes = {});
  // submit_analysing and analysed at once (tests, and scenes analysed beforehand).
  std::string submit(const std::string& name, int priority, const Manifest& manifest,
                     int bucket_size, std::vector<FrameSpec> frames, const std::string& error,
                     const std::string& output_override = "", std::vector<MakeSpec> makes = {});
  // A stored job whose analysis is not cached: listed as analysing until restore() is called.
  void restore_analysing(const JobStore::StoredJob& stored);
  // Re-creates a stored job after a restart (frames from analysing its scene again); replaces
  // the restore_analysing record of the same job unless that was cancelled meanwhile.
  // Made maps come back from the store: their tasks are not run again.
  void restore(const JobStore::StoredJob& stored, std::vector<FrameSpec> frames,
               const std::string& error, std::vector<MakeSpec> makes = {});
  bool cancel(const std::string& job_id);
  std::optional<JobRec> job(const std::string& job_id) const;
  // Calls fn(job, workers_busy) under the lock, without copying the job; false if unknown.
  bool with_job(const std::string& job_id, const std::function<void(const JobRec&, int)>& fn) const;
  std::optional<PixelRect> bucket_rect(const std::string& job_id, int frame, int bucket) const;
  std::vector<JobRec> jobs() const;
  int workers_busy(const std::string& job_id) const;

  // Workers. A lease is of buckets of one frame or of one make task (LeaseGrant::make): a
  // job's make tasks whose inputs are ready go first, since frames wait for them.
  std::string register_worker(const std::string& name, const std::string& version, int cores,
                              std::string* error);
  std::optional<LeaseGrant> lease(const std::string& worker_id, int max_buckets,
                                  bool* unknown_worker);
  std::vector<std::string> heartbeat(const std::string& worker_id,
                                     const std::vector<std::string>& lease_ids,
                                     bool* unknown_worker);
  // True when this worker holds, or held until recently, a lease of this bucket: the only
  // tiles the coordinator stores. A registered worker is required.
  bool may_deliver(const std::string& worker_id, const std::string& lease_id,
                   const std::string& job_id, int frame, int bucket) const;
  // The tile must already be durable (its file written) when this is called. A tile that
  // arrives on a live lease renews it: a worker that is delivering is alive.
  CompleteResult complete(const std::string& worker_id, const std::string& lease_id,
                          const std::string& job_id, int frame, int bucket,
                          const std::string& tile_digest, const RenderCounters& counters = {});
  // Several tiles at once, each as complete() takes it, with one commit to the store for
  // all of them (a worker's batch). Results in order. `accepted(i, frame)`, when given, runs
  // for each tile taken, before anyone can see its bucket done (its frame's writer waits).
  using OnAccepted = std::function<void(size_t index, const FrameSpec& frame)>;
  std::vector<CompleteResult> complete_all(const std::vector<TileDelivery>& tiles,
                                           const OnAccepted& accepted = {});
  // A worker gives up buckets of its live lease. A scene failure fails the job only once
  // confirmed (a second worker reports one, or the only live worker reports it again);
  // until then the buckets go back to the queue. Returns why the report was refused, or "".
  std::string fail(const std::string& worker_id, const std::string& lease_id,
                   const std::string& job_id, int frame, const std::vector<int>& buckets,
                   bool scene_error, const std::string& message);
  // Make tasks (job_manager_makes.cpp). True when this worker holds, or held until
  // recently, a lease of this make task: the only file the coordinator stores for it.
  bool may_make(const std::string& worker_id, const std::string& lease_id,
                const std::string& job_id, int make) const;
  // The task's file, already stored as a blob (`made`: its digest and size). The first
  // result wins; a later one is compared by digest (a mismatch marks the worker suspect).
  CompleteResult complete_make(const std::string& worker_id, const std::string& lease_id,
                               const std::string& job_id, int make, const BundleEntry& made);
  // A worker could not make the file: as fail() for buckets (a scene failure, once
  // confirmed, fails the job with the worker's message). Returns why it was refused, or "".
  std::string fail_make(const std::string& worker_id, const std::string& lease_id,
                        const std::string& job_id, int make, bool scene_error,
                        const std::string& message);

  // Fails a job for the coordinator's own reasons (e.g. its frame cannot be written).
  void fail_job(const std::string& job_id, const std::string& error);
  // The scene's warnings, for clients to show (from the analysis, at submission or restore).
  void set_warnings(const std::string& job_id, std::vector<std::string> warnings);
  // Run-time warnings a worker met while rendering: added once each, at most kMaxJobWarnings
  // in all, each cut to kMaxWarningBytes.
  void add_warnings(const std::string& job_id, const std::vector<std::string>& warnings);
  static constexpr size_t kMaxJobWarnings = 200, kMaxWarningBytes = 2000;
  // `produced`: the frame's pass images later frames read (publish_pass_outputs).
  void frame_written(const std::string& job_id, int frame, const std::vector<std::string>& outputs,
                     std::map<std::string, BundleEntry> produced = {});
  // Written passes of unfinished jobs whose images are not published (after a restart).
  std::vector<std::pair<std::string, int>> passes_to_publish() const;
  // Publishes again (after a restart) the pass images of written frames.
  void set_produced(const std::string& job_id, int frame,
                    std::map<std::string, BundleEntry> produced);

  // Expires leases and forgets silent workers; returns the number of leases expired.
  int expire();
  long long leases_expired_total() const;
  long long speculative_leases_total() const;
  // Frames whose buckets are all done but whose displays are not written yet.
  std::vector<std::pair<std::string, int>> frames_to_write() const;
  // Bumped on every change, for watchers.
  unsigned long long generation() const;
  // Waits until the generation differs from `seen` or `max` has passed; returns the
  // generation then.
  unsigned long long wait_change(unsigned long long seen, std::chrono::milliseconds max) const;
  // How many times a frame's last bucket has been done; waits until that differs from `seen`
  // or `max` has passed (the frame writer's wake-up: a frame is written as soon as it is whole).
  unsigned long long wait_frame_complete(unsigned long long seen,
                                         std::chrono::milliseconds max) const;
  // How many times work may have become leasable (a job analysed or restored, buckets or a
  // make task put back, a make task or a pass done); waits until that differs from `seen`
  // or `max` has passed (a lease request that found nothing waits so: the worker starts as
  // soon as there is work, without asking many times a second).
  unsigned long long work_added() const;
  void wait_work(unsigned long long seen, std::chrono::milliseconds max) const;
  // Every wait above returns at once from now on (the coordinator is stopping).
  void stop_waits();
  size_t live_workers() const;
  std::vector<WorkerRec> workers() const;  // a snapshot, for the monitor and /metrics
  size_t active_leases() const;
  double now() const { return now_(); }  // the injected clock
  bool worker_suspect(const std::string& worker_id) const;

 private:
  // Puts the lease's buckets that are still leased under it back in the queue; with
  // count_attempt each counts a failed attempt, with avoid the worker is not given them again.
  void release_lease_locked(const LeaseRec& lease, bool count_attempt, bool avoid);
  void release_make_locked(JobRec& job, const LeaseRec& lease, bool count_attempt, bool avoid);
  std::optional<LeaseGrant> lease_make_locked(const std::string& worker_id, JobRec& job,
                                              bool alone);
  const LeaseRec* make_lease_locked(const std::string& worker_id, const std::string& lease_id,
                                    const std::string& job_id, int make) const;
  void log_waits_locked(const JobRec& job) const;
  // Marks done the make tasks whose maps the store kept (their blobs checked by the caller).
  void restore_makes_locked(JobRec& job, const JobStore::StoredJob& stored);
  std::optional<LeaseGrant> speculate_make_locked(const std::string& worker_id, JobRec& job);
  std::optional<LeaseGrant> speculate_locked(const std::string& worker_id,
                                             const std::vector<JobRec*>& order);
  LeaseRec new_lease_locked(const std::string& worker_id, const JobRec& job, int frame);
  size_t first_to_lease(const JobRec& j, size_t frame,
                        const std::function<bool(const BucketRec&)>& eligible) const;
  LeaseGrant grant_locked(JobRec& job, LeaseRec lease);
  const LeaseRec* tile_lease_locked(const std::string& worker_id, const std::string& lease_id,
                                    const std::string& job_id, int frame, int bucket) const;
  bool lease_open_locked(const LeaseRec& lease) const;
  // Moves a lease to the recently ended ones; returns the next live lease.
  std::map<std::string, LeaseRec>::iterator end_lease_locked(
      std::map<std::string, LeaseRec>::iterator it);
  void prune_ended_locked(double t);
  // Counts the worker's scene failure; once confirmed, fails the job with `message` (true).
  bool scene_failure_confirmed_locked(JobRec& job, const std::string& worker_id,
                                      const std::string& message);
  // The worker's live lease `lease_id` of the job, or leases_.end().
  std::map<std::string, LeaseRec>::iterator live_lease_locked(const std::string& worker_id,
                                                              const std::string& lease_id,
                                                              const std::string& job_id);
  CompleteResult duplicate_locked(const JobRec& job, const std::string& what,
                                  const std::string& which, const std::string& stored,
                                  const std::string& worker_id, const std::string& digest);
  void fail_job_locked(JobRec& job, const std::string& error);
  // complete() under the lock; the bucket's store row is added to `done` for the caller.
  CompleteResult complete_locked(const TileDelivery& t, std::vector<JobStore::DoneBucket>& done);
  void finish_if_done_locked(JobRec& job);
  JobRec* find_locked(const std::string& id);
  void touch_locked() {
    ++generation_;
    changed_.notify_all();
  }
  // Waits (locking mu_) until `counter`, one of the counters below, differs from `seen`, the
  // waits are stopped, or `max` has passed; returns the counter then.
  unsigned long long wait_moved(const unsigned long long& counter, unsigned long long seen,
                                std::chrono::milliseconds max) const;
  void work_added_locked() {
    ++work_added_;
    changed_.notify_all();
  }

  SchedulerConfig cfg_;
  JobStore* store_;
  Clock now_;
  std::string version_;
  mutable std::mutex mu_;
  std::vector<JobRec> jobs_;
  std::map<std::string, LeaseRec> leases_;
  // Leases that expired or were delivered recently: their late or duplicate tiles are still
  // recognised (ids increase, so the map is in age order).
  std::map<std::string, LeaseRec> ended_;
  std::deque<std::string> ended_order_;  // ended_'s ids in the order they ended
  long long leases_expired_total_ = 0;
  long long speculative_leases_ = 0;
  std::map<std::string, WorkerRec> workers_;
  long long next_seq_ = 1;
  unsigned long long next_id_ = 1;
  unsigned long long generation_ = 0;
  unsigned long long frames_completed_ = 0;
  unsigned long long work_added_ = 0;
  bool waits_stopped_ = false;
  mutable std::condition_variable changed_;  // a counter above moved, or waits_stopped_
};

}  // namespace reyes
