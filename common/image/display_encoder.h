#pragma once
// How a flat display stores a frame's pixels in its file: the channels it picks (colour,
// alpha, depth, AOV floats), the file's value type (8 or 16-bit integers or floats), and the
// exposure, quantization and dither that turn the frame's linear floats into them. Pixel by
// pixel (the dither is a hash of the pixel's place), so a frame can be encoded tile by tile as
// its tiles arrive and give the same bytes as encoding it whole.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/core/box.h"
#include "common/image/oiio_module.h"
#include "common/scene/options.h"

namespace reyes {

// A rectangle of a frame's float pixels, as a Tile or a FrameImage holds them: 4 floats of
// colour and alpha a pixel, 1 of depth, aov_floats of AOVs. A null plane reads as the frame's
// empty pixel (0, depth infinity, AOVs 0).
struct PixelView {
  PixelRect rect;
  const float* rgba = nullptr;
  const float* z = nullptr;
  const float* aov = nullptr;
  int aov_floats = 0;
};

class DisplayEncoder {
 public:
  // The display `d` as the file `path` (its extension picks the format when the display's
  // type does not) of the frame `frame`, whose pixels hold `aov_floats` AOV floats.
  DisplayEncoder(const DisplaySpec& d, const Options& opt, const PixelRect& frame, int aov_floats,
                 const std::string& path);
  const ImageFileSpec& spec() const { return spec_; }
  const std::string& format() const { return format_; }
  // Bytes of one value and of one row of the whole frame in the file.
  size_t value_bytes() const;
  size_t row_bytes() const { return size_t(spec_.width) * channels_.size() * value_bytes(); }
  // The pixels of `src` on frame rows [y0, y1) (clipped to the frame and to src), into `dst`,
  // which holds the file's rows y0.. of the whole frame's width.
  void encode(const PixelView& src, int y0, int y1, void* dst) const;

 private:
  // A file channel's source: 0..3 the pixel's rgba, 4 its depth, 5 + k its AOV float k.
  std::vector<int> channels_;
  std::string format_;
  ImageFileSpec spec_;
  QuantizeSpec q_;
  bool as_float_ = false;
  PixelRect frame_;
  int aov_floats_ = 0;
  uint32_t seed_ = 0;
  float gain_ = 1.0f, gamma_ = 1.0f, inv_gamma_ = 1.0f;
  float value(const PixelView& src, size_t p, int c) const;
  void store(float v, int channel, uint32_t pixel, int c, void* dst, size_t o) const;
};

// A display's pixels held in its file's own type for the whole frame (4 bytes a pixel for
// 8-bit RGBA, where the frame's floats take 16-20), filled as tiles are placed.
class EncodedDisplay {
 public:
  EncodedDisplay(const DisplaySpec& d, const Options& opt, const PixelRect& frame, int aov_floats,
                 const std::string& path);
  const DisplayEncoder& encoder() const { return encoder_; }
  void place(const PixelView& src);
  // Rows [y0, y1) of the file, as they are stored.
  const uint8_t* rows(int y0) const { return bytes_.data() + size_t(y0) * encoder_.row_bytes(); }
  size_t bytes() const { return bytes_.size(); }

 private:
  DisplayEncoder encoder_;
  std::vector<uint8_t> bytes_;
};

}  // namespace reyes
