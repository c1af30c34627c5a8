#include "common/image/tiff_writer.h"

#include <tbb/parallel_for.h>
#include <tiffio.h>
#include <zlib.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "common/core/tsan.h"
#include "common/image/oiio_module.h"

namespace reyes {

namespace {

constexpr int kRowsPerStrip = 32;

bool deflated(const ImageFileSpec& spec) {
  const std::string* c = spec.find_string("compression");
  return !c || *c == "zip" || *c == "deflate";  // OpenImageIO's default for TIFF is zip
}

int bytes_per_value(const ImageFileSpec& spec) {
  return spec.type == ImageFileSpec::Type::UInt8    ? 1
         : spec.type == ImageFileSpec::Type::UInt16 ? 2
                                                    : 4;
}

// libtiff's messages for this file, kept instead of printed.
int keep_message(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  auto* out = static_cast<std::string*>(user);
  if (out->empty()) *out = std::string(module ? module : "libtiff") + ": " + buf;
  return 1;
}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
struct OptionsFree {
  void operator()(TIFFOpenOptions* o) const { TIFFOpenOptionsFree(o); }
};

void set_fields(TIFF* t, const ImageFileSpec& spec) {
  const int C = static_cast<int>(spec.channel_names.size());
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(spec.width));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(spec.height));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(C));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * bytes_per_value(spec)));
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT,
               static_cast<uint16_t>(spec.type == ImageFileSpec::Type::Float ? SAMPLEFORMAT_IEEEFP
                                                                             : SAMPLEFORMAT_UINT));
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG));
  TIFFSetField(t, TIFFTAG_ORIENTATION, static_cast<uint16_t>(ORIENTATION_TOPLEFT));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC,
               static_cast<uint16_t>(C >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK));
  if (C == 4) {  // RenderMan's colours are premultiplied: associated alpha (alone: grey, Y)
    const uint16_t extra[] = {EXTRASAMPLE_ASSOCALPHA};
    TIFFSetField(t, TIFFTAG_EXTRASAMPLES, static_cast<uint16_t>(1), extra);
  }
  TIFFSetField(
      t, TIFFTAG_COMPRESSION,
      static_cast<uint16_t>(deflated(spec) ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE));
  TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, static_cast<uint32_t>(kRowsPerStrip));
  if (const std::string* s = spec.find_string("Software"))
    TIFFSetField(t, TIFFTAG_SOFTWARE, s->c_str());
  if (const std::string* s = spec.find_string("DateTime"))
    TIFFSetField(t, TIFFTAG_DATETIME, s->c_str());
}

// Each strip's bytes, made by `rows` and deflated (zlib, as TIFF's deflate compression stores
// them) in parallel.
std::vector<std::vector<unsigned char>> strips(const ImageFileSpec& spec, const TiffRows& rows,
                                               bool deflate, std::string* err) {
  const size_t row = size_t(spec.width) * spec.channel_names.size() * bytes_per_value(spec);
  const int n = (spec.height + kRowsPerStrip - 1) / kRowsPerStrip;
  std::vector<std::vector<unsigned char>> out(n);
  std::vector<int> failed(n, 0);
  // TBB's hand-offs, told to ThreadSanitizer (tsan.h): the frame `rows` reads, the strips back.
  tsan_release(&out);
  tbb::parallel_for(0, n, [&](int s) {
    tsan_acquire(&out);
    const int y0 = s * kRowsPerStrip, y1 = std::min(spec.height, y0 + kRowsPerStrip);
    const size_t len = row * (y1 - y0);
    if (!deflate) {
      out[s].resize(len);
      rows(y0, y1, out[s].data());
      tsan_release(&out);
      return;
    }
    std::vector<unsigned char> raw(len);
    rows(y0, y1, raw.data());
    uLongf size = compressBound(static_cast<uLong>(len));
    out[s].resize(size);
    failed[s] = compress2(out[s].data(), &size, raw.data(), static_cast<uLong>(len),
                          Z_DEFAULT_COMPRESSION) != Z_OK;
    out[s].resize(size);
    out[s].shrink_to_fit();
    tsan_release(&out);
  });
  tsan_acquire(&out);
  for (int f : failed)
    if (f) *err = "cannot deflate the image";
  return out;
}

}  // namespace

bool native_tiff_supports(const ImageFileSpec& spec) {
  const size_t C = spec.channel_names.size();
  const bool alpha_last = spec.alpha_channel < 0 || spec.alpha_channel == static_cast<int>(C) - 1;
  const std::string* c = spec.find_string("compression");
  return spec.width > 0 && spec.height > 0 && (C == 1 || C == 3 || C == 4) && alpha_last &&
         (C != 4 || spec.alpha_channel == 3) && spec.z_channel < 0 && spec.matrices.empty() &&
         (!c || *c == "none" || deflated(spec));
}

std::string write_tiff(const std::string& path, const ImageFileSpec& spec, const TiffRows& rows) {
  std::string message;
  std::unique_ptr<TIFFOpenOptions, OptionsFree> opts(TIFFOpenOptionsAlloc());
  TIFFOpenOptionsSetErrorHandlerExtR(opts.get(), keep_message, &message);
  TIFFOpenOptionsSetWarningHandlerExtR(opts.get(), keep_message, &message);
  std::string err;
  const auto data = strips(spec, rows, deflated(spec), &err);
  if (!err.empty()) return err;
  size_t total = 0;
  for (const auto& d : data) total += d.size();
  // Past what a classic TIFF's 32-bit offsets reach (with room for the tags): BigTIFF.
  const char* mode = total > (size_t(3) << 30) ? "w8" : "w";
  std::unique_ptr<TIFF, TiffCloser> t(TIFFOpenExt(path.c_str(), mode, opts.get()));
  if (!t) return message.empty() ? "cannot create the file" : message;
  set_fields(t.get(), spec);
  for (size_t s = 0; s < data.size(); ++s)
    if (TIFFWriteRawStrip(t.get(), static_cast<uint32_t>(s),
                          const_cast<unsigned char*>(data[s].data()),
                          static_cast<tmsize_t>(data[s].size())) < 0)
      return message.empty() ? "cannot write the file" : message;
  TIFF* raw = t.release();
  if (!TIFFFlush(raw)) {
    TIFFClose(raw);
    return message.empty() ? "cannot write the file" : message;
  }
  TIFFClose(raw);
  return "";
}

}  // namespace reyes
