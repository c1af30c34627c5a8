#pragma once
// Writes a frame's Display (plain TIFFs with libtiff, tiff_writer.h; flat EXRs with OpenEXR,
// exr_writer.h; the rest through OpenImageIO), its pixels encoded for the file by
// display_encoder.h (channels, exposure, quantization, dither; the format from the display type
// or the file extension).
#include <string>
#include <vector>

#include "common/image/frame_image.h"
#include "common/scene/options.h"

namespace reyes {

struct ImageFileSpec;  // oiio_module.h

// Display `index` of the frame's displays, as the file `path`: from the frame's encoding of
// it (FrameImage::for_displays) or from its float pixels. Throws std::runtime_error naming the
// file on failure.
void write_display(const FrameImage& image, size_t index, const DisplaySpec& display,
                   const Options& options, const std::string& path);

// The frame's displays, or when it names none the one RenderMan renderers write by default:
// an RGBA TIFF named after the scene (`stem`.tif).
std::vector<DisplaySpec> displays_or_default(const Options& options, const std::string& stem);

// A deepexr display: the frame's deep pixels as a tiled deep OpenEXR (deep_writer.cpp).
void write_deep_display(const FrameImage& image, const DisplaySpec& display, const Options& options,
                        const std::string& path);

// The attributes every image file carries: the software, and with SOURCE_DATE_EPOCH set a
// fixed time stamp (so a render gives the same bytes on every path).
void add_provenance(ImageFileSpec& spec);

// OIIO format name for a display ("tiff", "openexr", "png"), from type then extension.
std::string display_format(const DisplaySpec& display, const std::string& path);

}  // namespace reyes
