#pragma once
// Stitches a finished frame from its stored tiles (placement only) and writes its displays
// into the job's output folder.
#include <filesystem>
#include <string>
#include <vector>

#include "coordinator/job_types.h"
#include "coordinator/tile_store.h"

namespace reyes {

// Output names for every frame's displays: the display's file name (no folders), with the
// frame number added when several frames would write the same name.
std::vector<std::vector<std::string>> output_names(const std::vector<FrameRec>& frames,
                                                   const std::string& scene_stem);

// An empty image of the frame, as its tiles are placed into: only what its displays write.
FrameImage frame_image_for(const FrameSpec& frame);

// Returns the names written; throws std::runtime_error when a tile is missing or corrupt
// or an image cannot be written.
std::vector<std::string> write_frame(const std::filesystem::path& data_dir, const TileStore& tiles,
                                     const JobRec& job, int frame);

// The scene's Display names of a frame (a default when it has none), in order.
std::vector<std::string> display_paths(const FrameSpec& f, const std::string& scene_stem);

std::filesystem::path output_dir(const std::filesystem::path& data_dir, const std::string& job);

}  // namespace reyes
