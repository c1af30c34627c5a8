#include "cli/progress_bar.h"

#include <unistd.h>

namespace reyes {

bool stream_is_terminal(std::FILE* f) { return isatty(fileno(f)) != 0; }

ProgressBar::ProgressBar(std::FILE* out, std::string label, bool enabled)
    : out_(out),
      label_(std::move(label)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(int done, int total) {
  if (!enabled_ || total <= 0) return;
  std::lock_guard lock(mu_);
  auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  constexpr int kWidth = 30;
  int filled = static_cast<int>(kWidth * static_cast<double>(done) / total);
  std::string bar(filled, '#');
  bar.resize(kWidth, '-');
  std::fprintf(out_, "\r%s [%s] %d/%d buckets  %.1fs  ETA %.1fs   ", label_.c_str(), bar.c_str(),
               done, total, elapsed, eta);
  std::fflush(out_);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
}

}  // namespace reyes
