#pragma once
// The scene analysis child process: `<binary> __analyze-scene DATA_DIR KEY MEMORY CPU`.
// It holds itself to a memory cap (address space) and a CPU-time cap first, then unpacks
// the bundle DATA_DIR/scenes/KEY.manifest names from DATA_DIR/blobs, analyses its scene
// and writes DATA_DIR/scenes/KEY.analysis (frame_summary text). Exit 0: analysed (the
// scene may have errors, kept in the file); 2: the bundle could not be unpacked.
// reyes-coordinator runs it (the embedded farm of `reyes render` analyses in its own process).
namespace reyes {

inline constexpr const char* kAnalysisChildArg = "__analyze-scene";

// True when argv asks for the analysis child; then *rc is its exit code.
bool run_analysis_child_if_asked(int argc, char** argv, int* rc);

}  // namespace reyes
