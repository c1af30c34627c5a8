#pragma once
// Prometheus text exposition (format 0.0.4): gauges and counters written on each scrape
// from the owner's state, and a thread-safe histogram.
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace reyes {

// Writes "# HELP", "# TYPE" and one sample per (labels, value); labels like `state="done"`
// (empty for none).
void write_metric(std::string& out, const std::string& name, const std::string& type,
                  const std::string& help,
                  const std::vector<std::pair<std::string, double>>& samples);

class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);
  void observe(double value);
  void write(std::string& out, const std::string& name, const std::string& help) const;

 private:
  mutable std::mutex mu_;
  std::vector<double> bounds_;
  std::vector<uint64_t> counts_;  // per bucket (not cumulative); the last is +Inf
  double sum_ = 0;
  uint64_t count_ = 0;
};

// Bucket bounds for render seconds of one bucket: 1 ms to about 2 minutes.
std::vector<double> render_seconds_bounds();

}  // namespace reyes
