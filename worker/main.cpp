// reyes-worker: renders buckets for a coordinator.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <thread>

#include "worker/worker.h"

namespace {
reyes::Worker* g_worker = nullptr;
void on_signal(int) {
  if (g_worker) g_worker->stop();  // finish the lease in hand, then exit
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reyes-worker: renders buckets for a reyes coordinator"};
  reyes::WorkerConfig cfg;
  std::string cache_dir;
  app.add_option("--coordinator", cfg.coordinator, "coordinator address host:port")->required();
  app.add_option("--threads", cfg.threads, "render threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--name", cfg.name, "worker name shown by the coordinator");
  app.add_option("--cache-dir", cache_dir, "folder for the bundle cache");
  app.add_option("--cache-bytes", cfg.cache_bytes, "size bound of the blob cache")
      ->capture_default_str();
  app.add_option("--version-override", cfg.version, "report this version (tests only)")->group("");
  app.set_version_flag("--version", std::string("reyes-worker ") + REYES_VERSION);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("[%H:%M:%S.%e] [worker] %^%l%$ %v");
  if (!cache_dir.empty()) cfg.cache_dir = cache_dir;
  reyes::Worker worker(cfg);
  g_worker = &worker;
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  return worker.run();
}
