#pragma once
// The coordinator's scene analysis, held to its own caps: each bundle is analysed once, in
// a child process (coordinator/analysis_child) capped in memory and CPU time and killed
// past a wall-clock deadline, and the result is cached beside the bundle
// (data/scenes/KEY.analysis) so neither a resubmission nor a restart analyses it again.
// A scene cannot raise these caps: its own Option "limits" apply inside them.
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>

#include "common/bundle/manifest.h"
#include "coordinator/scene_analysis.h"

namespace reyes {

struct AnalysisCaps {
  long long memory_bytes = 2LL << 30;         // address space of the analysis process
  double seconds = 120;                       // CPU time; wall clock is twice this plus 5 s
  long long max_buckets_per_frame = 1 << 20;  // --max-buckets-per-frame
  long long max_buckets_per_job = 1 << 22;    // --max-buckets-per-job
  int max_running = 2;                        // analyses at once; more wait their turn
  // The binary to run as the analysis child: one whose main() calls
  // run_analysis_child_if_asked (reyes-coordinator). Empty: analysed in this process
  // without the memory and time caps (the embedded farm, tests that embed a coordinator).
  std::string child_binary;
  // Compiled shaders, shared by every analysis (compile_cache.h): empty is
  // <data dir>/shaders, "off" none.
  std::filesystem::path shader_cache_dir;
};

class SceneAnalyzer {
 public:
  SceneAnalyzer(std::filesystem::path data_dir, AnalysisCaps caps);
  // The scene's frames, or its errors (scene errors and exceeded caps in .error; .unpacked
  // false when the bundle could not be unpacked, e.g. the data dir is full).
  SceneAnalysis analyze(const Manifest& m, int bucket_size_override);
  // The cached analysis of this bundle, if it was analysed before.
  std::optional<SceneAnalysis> cached(const Manifest& m) const;
  // Kills a running analysis child; analyze() then returns at once, .unpacked false.
  void stop();
  static std::string key_of(const Manifest& m);
  // The coordinator's own caps on a scene's frames: "" when within them.
  std::string check_caps(const SceneAnalysis& a, int bucket_size_override) const;

 private:
  SceneAnalysis run_child(const Manifest& m, const std::string& key);
  static SceneAnalysis stopped();
  SceneAnalysis run_here(const Manifest& m, const std::string& key);
  std::filesystem::path base(const std::string& key) const;
  std::filesystem::path shader_cache() const;

  std::filesystem::path data_dir_;
  AnalysisCaps caps_;
  std::mutex mu_;
  std::condition_variable cv_;
  int running_ = 0;
  std::atomic<bool> stopping_{false};
};

}  // namespace reyes
