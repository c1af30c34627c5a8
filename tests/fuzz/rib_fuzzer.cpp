// libFuzzer entry point: any bytes as a RIB file, through the tokenizer, parser and scene
// builder, then the per-frame setup the renderer does first (bounds of every primitive).
// A crash, a sanitizer report, a hang or an allocation over libFuzzer's -rss_limit_mb is a
// bug: bad input must end as a clear error or a scene.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "common/reyes/frame_setup.h"
#include "common/rib/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 20)) return -1;  // keep inputs small: the corpus is RIB text
  std::string text(reinterpret_cast<const char*>(data), size);
  reyes::Diagnostics diag;
  diag.set_quiet(true);
  // Archives resolve under a folder that does not exist: no file outside the input is read.
  reyes::BuildResult r =
      reyes::load_rib_text(text, "fuzz.rib", std::filesystem::path("/nonexistent-fuzz-root"), diag);
  for (const auto& frame : r.frames) {
    if (frame->options.xres > 4096 || frame->options.yres > 4096) continue;
    reyes::FrameSetup setup(*frame);
    (void)setup;
  }
  return 0;
}
