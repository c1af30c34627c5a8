#pragma once
// What the coordinator counts as it serves, for /metrics: bytes moved each way, buckets
// completed, and how long workers took per bucket. Updated by the gRPC adapters.
#include <atomic>

#include "common/net/prometheus.h"

namespace reyes {

struct FarmCounters {
  std::atomic<long long> blob_bytes_in{0};     // bundle blobs uploaded by clients
  std::atomic<long long> blob_bytes_out{0};    // blobs sent to workers
  std::atomic<long long> tile_bytes_in{0};     // encoded tiles received
  std::atomic<long long> output_bytes_out{0};  // images fetched by clients
  std::atomic<long long> buckets_accepted{0}, buckets_rejected{0};
  Histogram bucket_seconds{render_seconds_bounds()};  // as the workers report it
};

}  // namespace reyes
