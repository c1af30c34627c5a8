// Coordinator throughput: bucket leases per second for a job of 10,000 buckets, with many
// light workers (each leases one bucket and completes it at once). Two layers: the job
// manager alone (pure logic + SQLite), and the whole coordinator over gRPC on loopback.
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "common/core/sha256.h"
#include "common/image/tile_codec.h"
#include "coordinator/coordinator.h"
#include "coordinator/job_manager.h"
#include "reyes/v1/farm.grpc.pb.h"

namespace reyes {
namespace {

std::vector<FrameSpec> ten_thousand_buckets() {
  FrameSpec f;
  f.number = 1;
  f.image = {0, 0, 1600, 1600};  // 100 x 100 buckets of 16
  f.bucket_w = f.bucket_h = 16;
  return {f};
}

void BM_JobManagerLeases(benchmark::State& state) {
  const bool durable = state.range(0) != 0;
  auto dir = std::filesystem::temp_directory_path() / "reyes_bench_store";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    JobStore store(dir / "c.db", durable);  // durable: fsync every commit
    JobManager jm(
        {}, &store, [] { return 0.0; }, "b");
    std::string job = jm.submit("bench", 0, {}, 0, ten_thousand_buckets(), "");
    std::string err;
    std::vector<std::string> workers;
    for (int i = 0; i < 64; ++i) workers.push_back(jm.register_worker("w", "b", 1, &err));
    state.ResumeTiming();
    size_t n = 0;
    for (bool more = true; more;) {
      more = false;
      for (const auto& w : workers) {
        auto g = jm.lease(w, 1, nullptr);
        if (!g) continue;
        more = true;
        jm.complete(w, g->lease_id, job, g->frame, g->buckets[0].first, "d");
        ++n;
      }
    }
    state.counters["leases"] = static_cast<double>(n);
  }
  state.counters["leases_per_s"] =
      benchmark::Counter(10000.0 * state.iterations(), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_JobManagerLeases)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("durable")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// The coordinator over gRPC: `threads` light workers lease one bucket and return a tiny tile.
void BM_CoordinatorLeasesOverGrpc(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  auto dir = std::filesystem::temp_directory_path() / "reyes_bench_coord";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    CoordinatorConfig cfg;
    cfg.listen = "127.0.0.1:0";
    cfg.data_dir = dir;
    cfg.scheduler.max_buckets_per_lease = 1;
    cfg.idle_lease_wait_ms = 0;  // a light worker stops at its first empty answer: no wait
    Coordinator coord(cfg);
    std::string err;
    if (!coord.start(&err)) {
      state.SkipWithError(err.c_str());
      return;
    }
    std::string job = coord.manager().submit("bench", 0, {}, 0, ten_thousand_buckets(), "");
    auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(coord.port()),
                                       grpc::InsecureChannelCredentials());
    std::atomic<int> leased{0};
    state.ResumeTiming();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        auto stub = v1::Workers::NewStub(channel);
        v1::RegisterWorkerRequest rr;
        rr.set_version(REYES_VERSION);
        rr.set_name("light");
        v1::RegisterWorkerResponse reg;
        grpc::ClientContext rc;
        if (!stub->RegisterWorker(&rc, rr, &reg).ok()) return;
        for (;;) {
          v1::LeaseRequest lr;
          lr.set_worker_id(reg.worker_id());
          lr.set_max_buckets(1);
          v1::LeaseResponse resp;
          grpc::ClientContext lc;
          if (!stub->LeaseBuckets(&lc, lr, &resp).ok() || resp.leases_size() == 0) return;
          const auto& l = resp.leases(0);
          const auto& b = l.buckets(0);
          Tile tile;
          tile.rect = {b.x0(), b.y0(), b.x1(), b.y1()};
          tile.rgba.assign(tile.pixels() * 4, 0.5f);
          tile.z.assign(tile.pixels(), 1.0f);
          v1::CompleteBucketRequest cr;
          cr.set_worker_id(reg.worker_id());
          cr.set_lease_id(l.lease_id());
          cr.set_job_id(l.job_id());
          cr.set_frame(l.frame());
          cr.set_bucket(b.index());
          cr.set_tile(encode_tile(tile));
          cr.set_tile_digest(sha256_hex(cr.tile()));
          v1::CompleteBucketResponse cresp;
          grpc::ClientContext cc;
          stub->CompleteBucket(&cc, cr, &cresp);
          ++leased;
        }
      });
    for (auto& t : pool) t.join();
    state.PauseTiming();
    state.counters["leases"] = leased.load();
    coord.shutdown();
    state.ResumeTiming();
  }
  state.counters["leases_per_s"] =
      benchmark::Counter(10000.0 * state.iterations(), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_CoordinatorLeasesOverGrpc)
    ->Arg(16)
    ->Arg(64)
    ->ArgName("workers")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace reyes
