// reyes_oiio.so's image files (oiio_module.h): writing a display's pixels and reading an
// image, and the module's table of entry points.
#include <OpenImageIO/deepdata.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "common/image/oiio_module.h"
#include "common/texture/oiio_texture.h"

namespace reyes {

namespace {

OIIO::TypeDesc type_of(ImageFileSpec::Type t) {
  switch (t) {
    case ImageFileSpec::Type::Float:
      return OIIO::TypeDesc::FLOAT;
    case ImageFileSpec::Type::UInt16:
      return OIIO::TypeDesc::UINT16;
    case ImageFileSpec::Type::UInt8:
      break;
  }
  return OIIO::TypeDesc::UINT8;
}

std::string write_image(const std::string& path, const std::string& format, const ImageFileSpec& s,
                        const void* pixels) {
  const OIIO::TypeDesc type = type_of(s.type);
  OIIO::ImageSpec spec(s.width, s.height, static_cast<int>(s.channel_names.size()), type);
  spec.channelnames = s.channel_names;
  if (s.alpha_channel >= 0) spec.alpha_channel = s.alpha_channel;
  if (s.z_channel >= 0) spec.z_channel = s.z_channel;
  for (const auto& [name, m] : s.matrices) spec.attribute(name, OIIO::TypeMatrix, m.data());
  spec.full_x = 0;
  spec.full_y = 0;
  spec.x = 0;
  spec.y = 0;
  for (const auto& [name, value] : s.strings) spec.attribute(name, value);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format);
  if (!out) return "no OpenImageIO writer for format \"" + format + "\"";
  if (!out->open(path, spec)) return out->geterror();
  if (!out->write_image(type, pixels)) return out->geterror();
  if (!out->close()) return out->geterror();
  return {};
}

// The samples' floats into `dd` (all float channels): channel c of a sample is its float
// picks[c] of `stride`.
void fill_deep(OIIO::DeepData& dd, const uint32_t* counts, const float* samples, int stride,
               const int* picks) {
  const int nch = dd.channels();
  size_t at = 0;
  for (int64_t p = 0; p < dd.pixels(); ++p) {
    const uint32_t n = counts[p];
    if (n == 0) continue;
    // DeepData interleaves a pixel's samples, channels in order: fill that memory directly.
    float* dst = static_cast<float*>(dd.data_ptr(p, 0, 0));
    bool packed = dd.samplesize() == size_t(nch) * sizeof(float);
    for (int c = 1; c < nch && packed; ++c)
      packed = static_cast<float*>(dd.data_ptr(p, c, 0)) - dst == c;
    for (uint32_t k = 0; k < n; ++k) {
      const float* src = samples + (at + k) * stride;
      for (int c = 0; c < nch; ++c) {
        if (packed)
          dst[size_t(k) * nch + c] = src[picks[c]];
        else
          dd.set_deep_value(p, c, int(k), src[picks[c]]);
      }
    }
    at += n;
  }
}

std::string write_deep_image(const std::string& path, const ImageFileSpec& s,
                             const uint32_t* counts, const float* samples, int stride,
                             const int* picks) {
  const int nch = static_cast<int>(s.channel_names.size());
  OIIO::ImageSpec spec(s.width, s.height, nch, OIIO::TypeDesc::FLOAT);
  spec.channelnames = s.channel_names;
  spec.alpha_channel = s.alpha_channel;
  spec.z_channel = s.z_channel;
  spec.deep = true;
  spec.tile_width = spec.tile_height = 64;  // tiled, as PRMan's deepexr writes by default
  for (const auto& [name, value] : s.strings) spec.attribute(name, value);
  OIIO::DeepData dd;
  dd.init(int64_t(s.width) * s.height, nch, std::vector<OIIO::TypeDesc>(nch, OIIO::TypeDesc::FLOAT),
          s.channel_names);
  dd.set_all_samples({reinterpret_cast<const unsigned int*>(counts), dd.pixels()});
  fill_deep(dd, counts, samples, stride, picks);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create("openexr");
  if (!out) return "no OpenImageIO writer for format \"openexr\"";
  if (!out->supports("deepdata")) return "this OpenImageIO's OpenEXR writer cannot write deep data";
  if (!out->open(path, spec)) return out->geterror();
  if (!out->write_deep_image(dd)) return out->geterror();
  if (!out->close()) return out->geterror();
  return {};
}

std::string read_image(const std::string& path, int* w, int* h, int* channels,
                       std::vector<float>* px) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return "cannot read image: " + OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  *w = spec.width, *h = spec.height, *channels = spec.nchannels;
  px->resize(size_t(*w) * *h * *channels);
  if (!in->read_image(0, 0, 0, *channels, OIIO::TypeDesc::FLOAT, px->data()))
    return "cannot read pixels: " + in->geterror();
  return {};
}

const OiioModule kModule = {
    REYES_VERSION,
    write_image,
    write_deep_image,
    read_image,
    oiio_texture::make_texture_file,
    oiio_texture::make_latlong_file,
    oiio_texture::make_cube_face_file,
    oiio_texture::make_bump_file,
    oiio_texture::make_shadow_file,
    oiio_texture::create_texture_system,
    oiio_texture::destroy_texture_system,
    oiio_texture::set_texture_memory_mib,
    oiio_texture::open_texture,
    oiio_texture::texture_error,
    oiio_texture::invalidate_texture,
    oiio_texture::texture_stats,
};

}  // namespace

}  // namespace reyes

// The module is built with hidden visibility; this is what dlsym finds (once per process).
//
// OpenImageIO's thread pool has one thread fewer than its "threads" attribute (the caller
// joins in), and its TIFF writer compresses strips in parallel only when the pool has two
// threads or more: with the default (the core count) a 2-core machine deflated every image
// on one thread (0.4 s for 1920 x 1080, after the render). One more than the cores gives the
// pool a thread per core. The bytes of a file do not depend on it once the pool has two.
extern "C" __attribute__((visibility("default"))) const reyes::OiioModule* reyes_oiio_module() {
  static const bool threads_set = [] {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return OIIO::attribute("threads", std::max(3, cores + 1));
  }();
  (void)threads_set;
  return &reyes::kModule;
}
