#pragma once
// `reyes render SCENE.rib`: parse, render every frame, write every display.
#include <optional>
#include <string>

namespace reyes {

struct RenderCommandOptions {
  std::string scene;
  std::string output;  // replaces the first display's file when set
  int threads = 0;
  std::optional<int> bucket_size;
  bool stats = false;
  bool progress = true;
};

// Returns the process exit code: 0 on success, 1 on a scene or output error.
int run_render_command(const RenderCommandOptions& opt);

// The file a display of frame `frame` goes to, given -o and the number of frames.
std::string output_path(const std::string& display_name, const std::string& override_path,
                        bool first_display, int frame, int frame_count);

}  // namespace reyes
