#include "common/image/display_encoder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/core/sample_hash.h"
#include "common/image/image_writer.h"

namespace reyes {

namespace {

bool depth_display(const DisplaySpec& d) { return d.type == "zfile" || d.type == "shadow"; }

// Shadow maps keep the camera of their depth image as OIIO reads it: "worldtocamera" and
// "worldtoscreen", 4x4 float matrices in RenderMan's row-vector order (glm's storage order).
void add_depth_camera(ImageFileSpec& spec, const DepthCamera& cam) {
  for (const auto& [name, mat] :
       {std::pair<const char*, const Mat4*>{"worldtocamera", &cam.camera_from_world},
        {"worldtoscreen", &cam.screen_from_world}}) {
    std::array<float, 16> m;
    const double* p = &(*mat)[0][0];
    for (int k = 0; k < 16; ++k) m[k] = static_cast<float>(p[k]);
    spec.matrices.emplace_back(name, m);
  }
}

// An AOV display's channels: its floats in each pixel's AOV values. A display of one
// variable names them as image viewers expect (Y, or R G B); in a multi-channel image each
// variable is a layer (N.R N.G N.B, myval), as compositors read OpenEXR.
void aov_channels(const DisplaySpec& d, std::vector<int>& chans, std::vector<std::string>& names) {
  static const char* kTriple[] = {"R", "G", "B"};
  const bool alone = d.aov.size() == 1 && d.mode.empty();
  for (const AovChannel& a : d.aov)
    for (int c = 0; c < a.components; ++c) {
      chans.push_back(5 + a.offset + c);
      const std::string part = a.components == 3 ? kTriple[c] : std::to_string(c);
      if (alone)
        names.push_back(a.components == 1 ? "Y" : part);
      else
        names.push_back(a.components == 1 ? a.name : a.name + "." + part);
    }
}

int index_of(const std::vector<int>& chans, int c) {
  return static_cast<int>(std::find(chans.begin(), chans.end(), c) - chans.begin());
}

}  // namespace

DisplayEncoder::DisplayEncoder(const DisplaySpec& d, const Options& opt, const PixelRect& frame,
                               int aov_floats, const std::string& path)
    : format_(display_format(d, path)),
      q_(display_quantize(d, opt)),
      frame_(frame),
      aov_floats_(aov_floats),
      seed_(mix32(0xd17u + static_cast<uint32_t>(opt.frame_number))),
      gain_(opt.gain),
      gamma_(opt.gamma),
      inv_gamma_(1.0f / opt.gamma) {
  std::vector<std::string> names;
  const std::string mode = depth_display(d) ? "z" : d.mode;
  const bool rgb = mode.find("rgb") != std::string::npos;
  const bool alpha = mode.find('a') != std::string::npos;
  const bool depth = mode.find('z') != std::string::npos;
  if (rgb) channels_ = {0, 1, 2}, names = {"R", "G", "B"};
  if (alpha) channels_.push_back(3), names.push_back("A");
  if (depth) channels_.push_back(4), names.push_back("Z");
  aov_channels(d, channels_, names);
  const bool depth_only = channels_.size() == 1 && channels_[0] == 4;
  as_float_ = format_ == "openexr" || depth_only || q_.is_float() || (depth && format_ == "tiff");
  if (format_ == "png" || format_ == "jpeg" || format_ == "targa") as_float_ = false;
  if (!as_float_ && q_.is_float()) q_ = QuantizeSpec{};
  spec_.width = frame.width();
  spec_.height = frame.height();
  if (as_float_)
    spec_.type = ImageFileSpec::Type::Float;
  else
    spec_.type = q_.one > 255.0f ? ImageFileSpec::Type::UInt16 : ImageFileSpec::Type::UInt8;
  spec_.channel_names = names;
  if (alpha) spec_.alpha_channel = index_of(channels_, 3);
  if (depth) {
    spec_.z_channel = index_of(channels_, 4);
    add_depth_camera(spec_, opt.depth_camera);
  }
  if (auto it = d.string_params.find("compression"); it != d.string_params.end())
    spec_.strings.emplace_back("compression", it->second);
  add_provenance(spec_);
}

size_t DisplayEncoder::value_bytes() const {
  if (as_float_) return 4;
  return spec_.type == ImageFileSpec::Type::UInt16 ? 2 : 1;
}

// Pixel p of src's file channel c, with exposure (gain, then gamma) on colour; a depth that
// is not finite is the largest float.
float DisplayEncoder::value(const PixelView& src, size_t p, int c) const {
  const int k = channels_[c];
  if (k >= 5) {
    const int a = k - 5;
    const bool has = src.aov && src.aov_floats == aov_floats_ && a < src.aov_floats;
    return has ? src.aov[p * src.aov_floats + a] : 0.0f;
  }
  if (k == 4) {
    const float v = src.z ? src.z[p] : std::numeric_limits<float>::infinity();
    return std::isfinite(v) ? v : std::numeric_limits<float>::max();
  }
  float v = src.rgba ? src.rgba[p * 4 + k] : 0.0f;
  if (k < 3) {
    v *= gain_;
    if (gamma_ != 1.0f && v > 0.0f) v = std::pow(v, inv_gamma_);
  }
  return v;
}

// Value v of file channel c of a pixel, as value o of dst: a float as it is; an
// integer depth clamped; anything else quantized with its dither (integers through a 16-bit
// value, as they always were).
// `pixel`: the pixel's pixel_hash (sample_hash.h), the dither's first part.
void DisplayEncoder::store(float v, int channel, uint32_t pixel, int c, void* dst, size_t o) const {
  if (as_float_) {
    static_cast<float*>(dst)[o] = v;
    return;
  }
  float qv;
  if (channel == 4) {
    qv = std::clamp(v, q_.min, q_.max);
  } else {
    float dither = 0.0f;
    if (q_.dither != 0.0f) {
      const uint32_t h = sample_hash_in(pixel, static_cast<uint32_t>(c), 7);
      dither = q_.dither * (2.0f * to_unit_float(h) - 1.0f);
    }
    qv = std::clamp(std::round(q_.zero + (q_.one - q_.zero) * v + dither), q_.min, q_.max);
  }
  const auto u = static_cast<uint16_t>(qv);
  if (spec_.type == ImageFileSpec::Type::UInt16)
    static_cast<uint16_t*>(dst)[o] = u;
  else
    static_cast<uint8_t*>(dst)[o] = static_cast<uint8_t>(u);
}

void DisplayEncoder::encode(const PixelView& src, int y0, int y1, void* dst) const {
  const int C = static_cast<int>(channels_.size()), W = frame_.width();
  const int ya = std::max({frame_.y0 + y0, src.rect.y0, frame_.y0});
  const int yb = std::min({frame_.y0 + y1, src.rect.y1, frame_.y1});
  const int xa = std::max(src.rect.x0, frame_.x0), xb = std::min(src.rect.x1, frame_.x1);
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) {
      const size_t p = size_t(y - src.rect.y0) * src.rect.width() + (x - src.rect.x0);
      const size_t o = (size_t(y - frame_.y0 - y0) * W + (x - frame_.x0)) * C;
      const uint32_t pixel = pixel_hash(seed_, x, y);  // the dither's, once for its channels
      for (int c = 0; c < C; ++c) store(value(src, p, c), channels_[c], pixel, c, dst, o + c);
    }
}

EncodedDisplay::EncodedDisplay(const DisplaySpec& d, const Options& opt, const PixelRect& frame,
                               int aov_floats, const std::string& path)
    : encoder_(d, opt, frame, aov_floats, path),
      bytes_(encoder_.row_bytes() * size_t(frame.height())) {}

void EncodedDisplay::place(const PixelView& src) {
  encoder_.encode(src, 0, encoder_.spec().height, bytes_.data());
}

}  // namespace reyes
