#pragma once
// Plain TIFF displays written with libtiff, not OpenImageIO: one channel, RGB or RGBA, 8-bit,
// 16-bit or float, deflated or not. Loading OpenImageIO maps Debian's ~260 libraries of its
// plugins (about 130 MB of a process's memory and 0.3 s of start-up), so a frame that reads
// no map and writes such a display never loads it. Strips are deflated in parallel (zlib) and
// written as they are. Anything else (depth images and shadow maps with their cameras, other
// compressions, more channels) goes through OpenImageIO as before.
#include <functional>
#include <string>

namespace reyes {

struct ImageFileSpec;  // oiio_module.h

// Whether write_tiff can write `spec` as OpenImageIO would mean it.
bool native_tiff_supports(const ImageFileSpec& spec);

// The pixels are asked for a strip at a time: rows(y0, y1, dst) puts rows [y0, y1) (width *
// channels values of spec.type each) into dst, called from several threads at once for
// different strips. "" or the reason.
using TiffRows = std::function<void(int y0, int y1, void* dst)>;
std::string write_tiff(const std::string& path, const ImageFileSpec& spec, const TiffRows& rows);

}  // namespace reyes
