#pragma once
// A terminal progress bar (buckets done / total, elapsed, ETA). Silent when the stream is
// not a terminal, so piped output stays clean.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace reyes {

class ProgressBar {
 public:
  ProgressBar(std::FILE* out, std::string label, bool enabled);
  void update(int done, int total);
  void finish();

 private:
  std::FILE* out_;
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::mutex mu_;
};

bool stream_is_terminal(std::FILE* f);

}  // namespace reyes
