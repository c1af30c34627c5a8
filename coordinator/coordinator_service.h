#pragma once
// Thin gRPC adapters over the job manager and the blob store: they convert messages,
// check sizes and digests, and map errors to grpc::Status. No scheduling logic here.
#include <atomic>
#include <filesystem>

#include "common/bundle/blob_store.h"
#include "coordinator/coordinator.h"
#include "coordinator/farm_counters.h"
#include "coordinator/job_manager.h"
#include "reyes/v1/farm.grpc.pb.h"

namespace reyes {

class FarmServiceImpl final : public reyes::v1::Farm::Service {
 public:
  FarmServiceImpl(JobManager* jobs, BlobStore* blobs, const CoordinatorConfig* cfg,
                  const std::atomic<bool>* stopping, FarmCounters* counters)
      : jobs_(jobs), blobs_(blobs), cfg_(cfg), stopping_(stopping), counters_(counters) {}

  grpc::Status FindMissingBlobs(grpc::ServerContext*, const v1::FindMissingBlobsRequest*,
                                v1::FindMissingBlobsResponse*) override;
  grpc::Status PutBlobs(grpc::ServerContext*, grpc::ServerReader<v1::BlobChunk>*,
                        v1::PutBlobsResponse*) override;
  grpc::Status SubmitJob(grpc::ServerContext*, const v1::SubmitJobRequest*,
                         v1::SubmitJobResponse*) override;
  grpc::Status WatchJob(grpc::ServerContext*, const v1::WatchJobRequest*,
                        grpc::ServerWriter<v1::JobStatus>*) override;
  grpc::Status ListJobs(grpc::ServerContext*, const v1::ListJobsRequest*,
                        v1::ListJobsResponse*) override;
  grpc::Status GetJob(grpc::ServerContext*, const v1::GetJobRequest*, v1::JobStatus*) override;
  grpc::Status CancelJob(grpc::ServerContext*, const v1::CancelJobRequest*,
                         v1::CancelJobResponse*) override;
  grpc::Status FetchOutput(grpc::ServerContext*, const v1::FetchOutputRequest*,
                           grpc::ServerWriter<v1::OutputChunk>*) override;

 private:
  JobManager* jobs_;
  BlobStore* blobs_;
  const CoordinatorConfig* cfg_;
  const std::atomic<bool>* stopping_;
  FarmCounters* counters_;
};

class WorkersServiceImpl final : public reyes::v1::Workers::Service {
 public:
  WorkersServiceImpl(JobManager* jobs, BlobStore* blobs, const CoordinatorConfig* cfg,
                     FarmCounters* counters)
      : jobs_(jobs), blobs_(blobs), cfg_(cfg), counters_(counters) {}

  grpc::Status RegisterWorker(grpc::ServerContext*, const v1::RegisterWorkerRequest*,
                              v1::RegisterWorkerResponse*) override;
  grpc::Status LeaseBuckets(grpc::ServerContext*, const v1::LeaseRequest*,
                            v1::LeaseResponse*) override;
  grpc::Status Heartbeat(grpc::ServerContext*, const v1::HeartbeatRequest*,
                         v1::HeartbeatResponse*) override;
  grpc::Status CompleteBucket(grpc::ServerContext*, const v1::CompleteBucketRequest*,
                              v1::CompleteBucketResponse*) override;
  grpc::Status FailBucket(grpc::ServerContext*, const v1::FailBucketRequest*,
                          v1::FailBucketResponse*) override;
  grpc::Status GetBlobs(grpc::ServerContext*, const v1::GetBlobsRequest*,
                        grpc::ServerWriter<v1::BlobChunk>*) override;

 private:
  JobManager* jobs_;
  BlobStore* blobs_;
  const CoordinatorConfig* cfg_;
  FarmCounters* counters_;
};

// Message conversions shared by the adapters and the clients.
void to_proto(const Manifest& m, v1::Manifest* out);
Manifest from_proto(const v1::Manifest& m);
void to_proto(const JobRec& j, int workers_busy, double now, v1::JobStatus* out);
// Splits data into chunks of at most 1 MiB (one empty chunk for empty data).
std::vector<std::string> split_chunks(const std::string& data);

}  // namespace reyes
