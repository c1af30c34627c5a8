#include "common/image/image_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "common/core/sample_hash.h"
#include "common/core/source_date.h"
#include "common/image/exr_writer.h"
#include "common/image/oiio_module.h"
#include "common/image/tiff_writer.h"
#include "common/texture/texture_maker.h"

namespace reyes {

void add_provenance(ImageFileSpec& spec) {
  spec.strings.emplace_back("Software", "reyes-farm");
  // Reproducible files: with SOURCE_DATE_EPOCH set, the time stamp is that time, so the same
  // render gives the same bytes (otherwise the writer stamps the current time).
  if (auto stamp = source_date_stamp()) spec.strings.emplace_back("DateTime", *stamp);
}

std::string display_format(const DisplaySpec& d, const std::string& path) {
  if (d.type == "tiff" || d.type == "zfile" || d.type == "shadow") return "tiff";
  if (d.type == "openexr" || d.type == "exr" || d.is_deep()) return "openexr";
  if (d.type == "png") return "png";
  if (d.type == "jpeg") return "jpeg";
  if (d.type == "targa") return "targa";
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".exr") return "openexr";
  if (ext == ".png") return "png";
  if (ext == ".jpg" || ext == ".jpeg") return "jpeg";
  if (ext == ".tga") return "targa";
  return "tiff";
}

namespace {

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

bool depth_display(const DisplaySpec& d) { return d.type == "zfile" || d.type == "shadow"; }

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

void write_image_file(const FrameImage& image, const DisplaySpec& d, const Options& opt,
                      const std::string& path);

}  // namespace

void write_display(const FrameImage& image, const DisplaySpec& d, const Options& opt,
                   const std::string& path) {
  if (d.is_deep()) return write_deep_display(image, d, opt, path);
  if (d.type != "shadow") return write_image_file(image, d, opt, path);
  // A shadow display: the depth image, then a shadow map made from it in its place.
  const std::string depth = path + ".depth-part";
  write_image_file(image, d, opt, depth);
  std::string err = make_shadow_file(depth, path);
  std::error_code ec;
  std::filesystem::remove(depth, ec);
  if (!err.empty()) throw std::runtime_error(path + ": " + err);
}

namespace {

void write_image_file(const FrameImage& image, const DisplaySpec& d, const Options& opt,
                      const std::string& path) {
  const std::string format = display_format(d, path);
  std::vector<int> chans;  // 0..3 rgba, 4 z, 5 + k: AOV float k of the pixel
  std::vector<std::string> names;
  const std::string mode = depth_display(d) ? "z" : d.mode;
  if (display_aov_floats({d}) > image.aov_floats())
    throw std::runtime_error(path + ": the frame holds no values of the variables of mode \"" +
                             d.mode + "\"");
  if (mode.find("rgb") != std::string::npos) {
    chans = {0, 1, 2};
    names = {"R", "G", "B"};
  }
  if (mode.find('a') != std::string::npos) {
    chans.push_back(3);
    names.push_back("A");
  }
  if (mode.find('z') != std::string::npos) {
    chans.push_back(4);
    names.push_back("Z");
  }
  aov_channels(d, chans, names);
  QuantizeSpec q = display_quantize(d, opt);
  const bool depth_only = chans.size() == 1 && chans[0] == 4;
  bool as_float = format == "openexr" || depth_only || q.is_float() ||
                  (mode.find('z') != std::string::npos && format == "tiff");
  if (format == "png" || format == "jpeg" || format == "targa") as_float = false;
  if (!as_float && q.is_float()) q = QuantizeSpec{};
  const PixelRect& R = image.rect();
  const int W = R.width(), H = R.height(), C = static_cast<int>(chans.size());
  ImageFileSpec spec;
  spec.width = W;
  spec.height = H;
  if (as_float)
    spec.type = ImageFileSpec::Type::Float;
  else
    spec.type = q.one > 255.0f ? ImageFileSpec::Type::UInt16 : ImageFileSpec::Type::UInt8;
  spec.channel_names = names;
  if (mode.find('a') != std::string::npos)
    spec.alpha_channel = static_cast<int>(std::find(chans.begin(), chans.end(), 3) - chans.begin());
  if (mode.find('z') != std::string::npos) {
    spec.z_channel = static_cast<int>(std::find(chans.begin(), chans.end(), 4) - chans.begin());
    add_depth_camera(spec, opt.depth_camera);
  }
  if (auto it = d.string_params.find("compression"); it != d.string_params.end())
    spec.strings.emplace_back("compression", it->second);
  add_provenance(spec);

  const uint32_t seed = mix32(0xd17u + static_cast<uint32_t>(opt.frame_number));
  const float inv_gamma = 1.0f / opt.gamma;
  // Rows [y0, y1) as the file stores them, into dst: each value straight into the file's own
  // type (integers as a 16-bit value first, as they always were).
  auto encode_rows = [&](int y0, int y1, void* dst) {
    auto* f = static_cast<float*>(dst);
    auto* wide = static_cast<uint16_t*>(dst);
    auto* bytes = static_cast<uint8_t*>(dst);
    const bool sixteen = spec.type == ImageFileSpec::Type::UInt16;
    auto store_int = [&](size_t o, float v) {
      const auto u = static_cast<uint16_t>(v);
      if (sixteen)
        wide[o] = u;
      else
        bytes[o] = static_cast<uint8_t>(u);
    };
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t p = size_t(y) * W + x;
        for (int c = 0; c < C; ++c) {
          float v;
          if (chans[c] >= 5) {
            v = image.aov()[p * image.aov_floats() + (chans[c] - 5)];
          } else if (chans[c] == 4) {
            v = image.z()[p];
            if (!std::isfinite(v)) v = std::numeric_limits<float>::max();
          } else {
            v = image.rgba()[p * 4 + chans[c]];
            if (chans[c] < 3) {
              v *= opt.gain;
              if (opt.gamma != 1.0f && v > 0.0f) v = std::pow(v, inv_gamma);
            }
          }
          const size_t o = (size_t(y - y0) * W + x) * C + c;
          if (as_float) {
            f[o] = v;
            continue;
          }
          if (chans[c] == 4) {
            store_int(o, std::clamp(v, q.min, q.max));
            continue;
          }
          float dither = 0.0f;
          if (q.dither != 0.0f) {
            float u =
                to_unit_float(sample_hash(seed, R.x0 + x, R.y0 + y, static_cast<uint32_t>(c), 7));
            dither = q.dither * (2.0f * u - 1.0f);
          }
          float qv = std::round(q.zero + (q.one - q.zero) * v + dither);
          store_int(o, std::clamp(qv, q.min, q.max));
        }
      }
  };
  // Plain TIFFs and flat EXRs without OpenImageIO (tiff_writer.h, exr_writer.h): a frame that
  // reads no map never loads it. A plain TIFF is encoded strip by strip as it is deflated, so
  // no whole copy of the frame is made; the others take the whole image at once.
  std::string err;
  if (format == "tiff" && native_tiff_supports(spec)) {
    err = write_tiff(path, spec, encode_rows);
  } else {
    const size_t bytes = size_t(W) * H * C *
                         (as_float                                   ? 4
                          : spec.type == ImageFileSpec::Type::UInt16 ? 2
                                                                     : 1);
    std::vector<float> pixels((bytes + 3) / 4);
    encode_rows(0, H, pixels.data());
    if (format == "openexr" && native_exr_supports(spec))
      err = write_exr(path, spec, pixels.data());
    else
      err = oiio().write_image(path, format, spec, pixels.data());
  }
  if (!err.empty()) throw std::runtime_error(path + ": " + err);
}

}  // namespace

}  // namespace reyes
