#pragma once
// Writes a frame's Display through OpenImageIO: picks the channels for the display mode,
// applies exposure, quantization and dither, and chooses the format from the display type
// or the file extension.
#include <string>

#include "common/image/tile.h"
#include "common/scene/options.h"

namespace reyes {

// Throws std::runtime_error naming the file on failure.
void write_display(const FrameImage& image, const DisplaySpec& display, const Options& options,
                   const std::string& path);

// OIIO format name for a display ("tiff", "openexr", "png"), from type then extension.
std::string display_format(const DisplaySpec& display, const std::string& path);

}  // namespace reyes
