// reyes-coordinator: accepts jobs, leases buckets to workers, stitches and writes frames.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <thread>

#include "coordinator/coordinator.h"

namespace {
volatile std::sig_atomic_t g_signal = 0;
void on_signal(int s) { g_signal = s; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reyes-coordinator: the render farm's coordinator"};
  reyes::CoordinatorConfig cfg;
  std::string data_dir;
  app.add_option("--listen", cfg.listen, "address to serve on (host:port; port 0 picks one)")
      ->capture_default_str();
  app.add_option("--data-dir", data_dir, "folder for jobs, tiles, blobs and outputs")->required();
  app.add_option("--lease-timeout", cfg.scheduler.lease_seconds,
                 "seconds before an unrenewed lease expires")
      ->capture_default_str()
      ->check(CLI::Range(0.2, 3600.0));
  app.add_option("--max-attempts", cfg.scheduler.max_attempts,
                 "tries of one bucket before its job fails")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_flag("--fsync", cfg.fsync,
               "fsync every tile and commit: survive a machine crash, not only a killed process");
  std::string port_file;
  app.add_option("--port-file", port_file, "write the chosen port to this file once listening");
  app.set_version_flag("--version", std::string("reyes-coordinator ") + REYES_VERSION);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("[%H:%M:%S.%e] [coordinator] %^%l%$ %v");
  cfg.data_dir = data_dir;
  cfg.scheduler.worker_timeout_seconds = std::max(15.0, cfg.scheduler.lease_seconds * 3);
  reyes::Coordinator coord(cfg);
  std::string err;
  if (!coord.start(&err)) {
    spdlog::error("{}", err);
    return 1;
  }
  if (!port_file.empty()) {
    std::string tmp = port_file + ".tmp";
    if (FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%d\n", coord.port());
      std::fclose(f);
      std::rename(tmp.c_str(), port_file.c_str());
    }
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  while (!g_signal) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  spdlog::info("signal {}: shutting down", static_cast<int>(g_signal));
  coord.shutdown();
  return 0;
}
