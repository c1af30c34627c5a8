#include "coordinator/coordinator_service.h"

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <thread>

#include "common/core/sha256.h"
#include "common/image/tile_codec.h"
#include "coordinator/frame_writer.h"
#include "coordinator/scene_analysis.h"

namespace reyes {

using grpc::Status;
using grpc::StatusCode;

namespace {
double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
v1::JobState to_proto(JobState s) { return static_cast<v1::JobState>(static_cast<int>(s)); }
}  // namespace

std::vector<std::string> split_chunks(const std::string& data) {
  constexpr size_t kChunk = 1 << 20;
  std::vector<std::string> out;
  for (size_t off = 0; off < data.size(); off += kChunk) out.push_back(data.substr(off, kChunk));
  if (out.empty()) out.emplace_back();
  return out;
}

namespace {
// Streams one named blob or file as chunks; `name_first` names the first chunk.
template <class Chunk, class Writer, class Namer>
bool stream_chunks(Writer* writer, const std::string& data, Namer name_first) {
  auto chunks = split_chunks(data);
  for (size_t i = 0; i < chunks.size(); ++i) {
    Chunk c;
    if (i == 0) name_first(c);
    c.set_data(chunks[i]);
    c.set_last(i + 1 == chunks.size());
    if (!writer->Write(c)) return false;
  }
  return true;
}
}  // namespace

void to_proto(const Manifest& m, v1::Manifest* out) {
  out->set_scene(m.scene);
  for (const auto& f : m.files) {
    auto* e = out->add_files();
    e->set_path(f.path);
    e->set_digest(f.digest);
    e->set_size(f.size);
  }
}

Manifest from_proto(const v1::Manifest& m) {
  Manifest out;
  out.scene = m.scene();
  for (const auto& f : m.files()) out.files.push_back({f.path(), f.digest(), f.size()});
  return out;
}

void to_proto(const JobRec& j, int workers_busy, double now, v1::JobStatus* out) {
  out->set_job_id(j.id);
  out->set_name(j.name);
  out->set_state(to_proto(j.state));
  out->set_priority(j.priority);
  out->set_error(j.error);
  out->set_workers_busy(workers_busy);
  out->set_elapsed_seconds((job_finished(j.state) ? j.finished : now) - j.started);
  out->set_grids_shaded_again(j.grids_shaded_again);
  for (const auto& f : j.frames) {
    auto* fp = out->add_frames();
    fp->set_frame(f.spec.number);
    fp->set_buckets_total(static_cast<int>(f.buckets.size()));
    fp->set_buckets_done(f.done);
    fp->set_width(f.spec.image.width());
    fp->set_height(f.spec.image.height());
    fp->set_written(f.written);
    for (const auto& o : f.outputs) {
      fp->add_outputs(o);
      out->add_outputs(o);
    }
    for (const auto& d :
         display_paths(f.spec, std::filesystem::path(j.manifest.scene).stem().string()))
      fp->add_display_paths(d);
  }
}

// ---- Farm ------------------------------------------------------------------------------

Status FarmServiceImpl::FindMissingBlobs(grpc::ServerContext* ctx,
                                         const v1::FindMissingBlobsRequest* req,
                                         v1::FindMissingBlobsResponse* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  if (req->digests_size() > 1000000)
    return Status(StatusCode::RESOURCE_EXHAUSTED, "too many digests");
  for (const auto& d : req->digests())
    if (!blobs_->has(d)) resp->add_missing(d);
  return Status::OK;
}

Status FarmServiceImpl::PutBlobs(grpc::ServerContext* ctx,
                                 grpc::ServerReader<v1::BlobChunk>* reader,
                                 v1::PutBlobsResponse* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  v1::BlobChunk chunk;
  std::string digest, data;
  int stored = 0;
  while (reader->Read(&chunk)) {
    if (!chunk.digest().empty()) {
      digest = chunk.digest();
      data.clear();
    }
    if (digest.empty()) return Status(StatusCode::INVALID_ARGUMENT, "blob chunk without a digest");
    data += chunk.data();
    if (static_cast<long long>(data.size()) > cfg_->max_blob_bytes)
      return Status(StatusCode::RESOURCE_EXHAUSTED, "blob " + digest + " exceeds the limit of " +
                                                        std::to_string(cfg_->max_blob_bytes) +
                                                        " bytes");
    if (chunk.last()) {
      std::string err;
      if (!blobs_->put(digest, data, &err)) return Status(StatusCode::INVALID_ARGUMENT, err);
      counters_->blob_bytes_in += static_cast<long long>(data.size());
      ++stored;
      digest.clear();
      data.clear();
    }
  }
  resp->set_stored(stored);
  return Status::OK;
}

Status FarmServiceImpl::SubmitJob(grpc::ServerContext* ctx, const v1::SubmitJobRequest* req,
                                  v1::SubmitJobResponse* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  Manifest m = from_proto(req->manifest());
  std::string bad = validate_manifest(m, cfg_->max_bundle_bytes, cfg_->max_bundle_files);
  if (!bad.empty()) return Status(StatusCode::INVALID_ARGUMENT, bad);
  for (const auto& f : m.files)
    if (!blobs_->has(f.digest))
      return Status(StatusCode::FAILED_PRECONDITION,
                    "blob for \"" + f.path + "\" was not uploaded");
  if (req->bucket_size() < 0 || req->bucket_size() > 4096)
    return Status(StatusCode::INVALID_ARGUMENT, "bucket size must be in [0, 4096]");
  std::string key = sha256_hex(m.serialize()).substr(0, 24);
  SceneAnalysis a = analyze_bundle(m, *blobs_, cfg_->data_dir / "scenes" / key);
  std::string name = req->name().empty() ? m.scene : req->name();
  std::string override_name = std::filesystem::path(req->output_override()).filename().string();
  if (!req->output_override().empty() && (override_name.empty() || override_name == ".."))
    return Status(StatusCode::INVALID_ARGUMENT,
                  "bad output name \"" + req->output_override() + "\"");
  std::string id = jobs_->submit(name, req->priority(), m, req->bucket_size(), std::move(a.frames),
                                 a.error, override_name);
  spdlog::info("event=job_submitted job={} name=\"{}\" scene_error={}", id, name, !a.error.empty());
  resp->set_job_id(id);
  return Status::OK;
}

Status FarmServiceImpl::WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                                 grpc::ServerWriter<v1::JobStatus>* writer) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  unsigned long long seen = ~0ULL;
  auto last_sent = std::chrono::steady_clock::now();
  // Bounded: ends when the job finishes, the client goes away or the server stops.
  while (!ctx->IsCancelled() && !stopping_->load()) {
    unsigned long long gen = jobs_->generation();
    bool heartbeat_due = std::chrono::steady_clock::now() - last_sent > std::chrono::seconds(1);
    if (gen != seen || heartbeat_due) {
      v1::JobStatus st;
      bool finished = false;
      if (!jobs_->with_job(req->job_id(), [&](const JobRec& j, int busy) {
            to_proto(j, busy, wall_now(), &st);
            finished = job_finished(j.state);
          }))
        return Status(StatusCode::NOT_FOUND, "no job " + req->job_id());
      if (!writer->Write(st)) return Status::OK;
      seen = gen;
      last_sent = std::chrono::steady_clock::now();
      if (finished) return Status::OK;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return Status(StatusCode::UNAVAILABLE, "coordinator is shutting down");
}

Status FarmServiceImpl::ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest*,
                                 v1::ListJobsResponse* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  for (const auto& j : jobs_->jobs())
    to_proto(j, jobs_->workers_busy(j.id), wall_now(), resp->add_jobs());
  return Status::OK;
}

Status FarmServiceImpl::GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req,
                               v1::JobStatus* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  if (!jobs_->with_job(req->job_id(),
                       [&](const JobRec& j, int busy) { to_proto(j, busy, wall_now(), resp); }))
    return Status(StatusCode::NOT_FOUND, "no job " + req->job_id());
  return Status::OK;
}

Status FarmServiceImpl::CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req,
                                  v1::CancelJobResponse* resp) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  if (!jobs_->cancel(req->job_id()))
    return Status(StatusCode::NOT_FOUND, "no job " + req->job_id());
  resp->set_state(to_proto(jobs_->job(req->job_id())->state));
  return Status::OK;
}

Status FarmServiceImpl::FetchOutput(grpc::ServerContext* ctx, const v1::FetchOutputRequest* req,
                                    grpc::ServerWriter<v1::OutputChunk>* writer) {
  if (Status st = cfg_->client_tokens.check(ctx); !st.ok()) return st;
  auto j = jobs_->job(req->job_id());
  if (!j) return Status(StatusCode::NOT_FOUND, "no job " + req->job_id());
  if (j->state != JobState::Done)
    return Status(StatusCode::FAILED_PRECONDITION, std::string("job is ") +
                                                       job_state_name(j->state) +
                                                       (j->error.empty() ? "" : ": " + j->error));
  for (const auto& f : j->frames)
    for (const auto& name : f.outputs) {
      auto data = read_whole_file(output_dir(cfg_->data_dir, j->id) / name);
      if (!data) return Status(StatusCode::DATA_LOSS, "output " + name + " is missing");
      counters_->output_bytes_out += static_cast<long long>(data->size());
      if (!stream_chunks<v1::OutputChunk>(writer, *data,
                                          [&](v1::OutputChunk& c) { c.set_name(name); }))
        return Status::OK;
    }
  return Status::OK;
}

// ---- Workers ---------------------------------------------------------------------------

Status WorkersServiceImpl::RegisterWorker(grpc::ServerContext* ctx,
                                          const v1::RegisterWorkerRequest* req,
                                          v1::RegisterWorkerResponse* resp) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  std::string err;
  std::string id = jobs_->register_worker(req->name(), req->version(), req->cores(), &err);
  if (id.empty()) {
    spdlog::warn("event=worker_refused name=\"{}\" reason=\"{}\"", req->name(), err);
    return Status(StatusCode::FAILED_PRECONDITION, err);
  }
  resp->set_worker_id(id);
  resp->set_heartbeat_ms(static_cast<int>(cfg_->scheduler.lease_seconds * 1000 / 5));
  return Status::OK;
}

Status WorkersServiceImpl::LeaseBuckets(grpc::ServerContext* ctx, const v1::LeaseRequest* req,
                                        v1::LeaseResponse* resp) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  bool unknown = false;
  auto g = jobs_->lease(req->worker_id(), req->max_buckets(), &unknown);
  if (unknown) return Status(StatusCode::NOT_FOUND, "unknown worker; register again");
  if (!g) {
    resp->set_retry_after_ms(100);
    return Status::OK;
  }
  auto* l = resp->add_leases();
  l->set_lease_id(g->lease_id);
  l->set_job_id(g->job_id);
  l->set_frame(g->frame);
  to_proto(g->manifest, l->mutable_manifest());
  l->set_bucket_size(g->bucket_size);
  l->set_deadline_ms(static_cast<long long>(g->deadline * 1000));
  for (const auto& [index, r] : g->buckets) {
    auto* b = l->add_buckets();
    b->set_index(index);
    b->set_x0(r.x0);
    b->set_y0(r.y0);
    b->set_x1(r.x1);
    b->set_y1(r.y1);
  }
  return Status::OK;
}

Status WorkersServiceImpl::Heartbeat(grpc::ServerContext* ctx, const v1::HeartbeatRequest* req,
                                     v1::HeartbeatResponse* resp) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  bool unknown = false;
  std::vector<std::string> ids(req->lease_ids().begin(), req->lease_ids().end());
  for (const auto& c : jobs_->heartbeat(req->worker_id(), ids, &unknown))
    resp->add_cancelled_leases(c);
  resp->set_unknown_worker(unknown);
  return Status::OK;
}

Status WorkersServiceImpl::CompleteBucket(grpc::ServerContext* ctx,
                                          const v1::CompleteBucketRequest* req,
                                          v1::CompleteBucketResponse* resp) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  if (sha256_hex(req->tile()) != req->tile_digest())
    return Status(StatusCode::INVALID_ARGUMENT, "tile does not match its digest");
  auto found = jobs_->bucket_rect(req->job_id(), req->frame(), req->bucket());
  if (!found) return Status(StatusCode::NOT_FOUND, "no such job or bucket");
  const PixelRect rect = *found;
  std::string err;
  auto tile = decode_tile(req->tile(), size_t(rect.width()) * rect.height(), &err);
  if (!tile) return Status(StatusCode::INVALID_ARGUMENT, "bad tile: " + err);
  if (!(tile->rect == rect))
    return Status(StatusCode::INVALID_ARGUMENT, "tile rectangle does not match the bucket");
  // Durable before acknowledged.
  auto path =
      tile_path(cfg_->data_dir, req->job_id(), req->frame(), req->bucket(), req->tile_digest());
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !write_file_durably(path, req->tile(), cfg_->fsync))
    return Status(StatusCode::INTERNAL, "cannot store tile");
  CompleteResult r = jobs_->complete(req->worker_id(), req->lease_id(), req->job_id(), req->frame(),
                                     req->bucket(), req->tile_digest(), req->grids_shaded_again());
  counters_->tile_bytes_in += static_cast<long long>(req->tile().size());
  if (r.accepted) {
    ++counters_->buckets_accepted;
    if (req->render_seconds() > 0) counters_->bucket_seconds.observe(req->render_seconds());
  } else {
    ++counters_->buckets_rejected;
  }
  spdlog::debug(
      "event=bucket_complete job={} frame={} bucket={} worker={} seconds={:.4f} "
      "accepted={} reason=\"{}\"",
      req->job_id(), req->frame(), req->bucket(), req->worker_id(), req->render_seconds(),
      r.accepted, r.reason);
  resp->set_accepted(r.accepted);
  resp->set_reason(r.reason);
  return Status::OK;
}

Status WorkersServiceImpl::FailBucket(grpc::ServerContext* ctx, const v1::FailBucketRequest* req,
                                      v1::FailBucketResponse*) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  std::vector<int> buckets(req->buckets().begin(), req->buckets().end());
  jobs_->fail(req->worker_id(), req->lease_id(), req->job_id(), req->frame(), buckets,
              req->kind() == v1::FAILURE_SCENE, req->message());
  return Status::OK;
}

Status WorkersServiceImpl::GetBlobs(grpc::ServerContext* ctx, const v1::GetBlobsRequest* req,
                                    grpc::ServerWriter<v1::BlobChunk>* writer) {
  if (Status st = cfg_->worker_tokens.check(ctx); !st.ok()) return st;
  for (const auto& d : req->digests()) {
    auto data = blobs_->get(d);
    if (!data) return Status(StatusCode::NOT_FOUND, "no blob " + d);
    counters_->blob_bytes_out += static_cast<long long>(data->size());
    if (!stream_chunks<v1::BlobChunk>(writer, *data, [&](v1::BlobChunk& c) { c.set_digest(d); }))
      return Status::OK;
  }
  return Status::OK;
}

}  // namespace reyes
