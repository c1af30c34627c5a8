#pragma once
// The coordinator's HTTP face (--http ADDR): Prometheus /metrics, the web monitor page (/),
// its JSON status (/api/status) and a live preview of a frame from the tiles done so far
// (/api/preview?job=J&frame=I). Reads the job manager's state; changes nothing.
#include <filesystem>
#include <optional>
#include <string>

#include "common/net/http_server.h"
#include "common/net/transport.h"
#include "coordinator/farm_counters.h"
#include "coordinator/job_manager.h"
#include "coordinator/tile_store.h"

namespace reyes {

class Monitor {
 public:
  Monitor(const JobManager* jobs, const FarmCounters* counters, const TileStore* tiles,
          std::filesystem::path data_dir)
      : jobs_(jobs), counters_(counters), tiles_(tiles), data_dir_(std::move(data_dir)) {}
  // With tokens, every route wants one: "Authorization: Bearer T" (Prometheus scrapes) or
  // "?token=T" (the page passes on the one it was opened with); else 401.
  void install(HttpServer& http, const TokenGate* tokens) const;

  std::string metrics() const;
  std::string status_json() const;
  // The frame at most `max_side` pixels on its longer side: "RGBA" + width + height (uint32,
  // little-endian) + 8-bit RGBA rows; buckets not done yet are transparent.
  std::optional<std::string> preview(const std::string& job, int frame, int max_side) const;

 private:
  const JobManager* jobs_;
  const FarmCounters* counters_;
  const TileStore* tiles_;
  std::filesystem::path data_dir_;
};

}  // namespace reyes
