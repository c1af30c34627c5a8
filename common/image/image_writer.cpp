#include "common/image/image_writer.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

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

void write_image_file(const FrameImage& image, const EncodedDisplay* encoded, const DisplaySpec& d,
                      const Options& opt, const std::string& path);

}  // namespace

void write_display(const FrameImage& image, size_t index, const DisplaySpec& d, const Options& opt,
                   const std::string& path) {
  if (d.is_deep()) return write_deep_display(image, d, opt, path);
  // The frame's encoding of this display, when it was made for a file of this format.
  const EncodedDisplay* encoded = image.encoded(index);
  if (encoded && encoded->encoder().format() != display_format(d, path)) encoded = nullptr;
  if (d.type != "shadow") return write_image_file(image, encoded, d, opt, path);
  // A shadow display: the depth image, then a shadow map made from it in its place.
  const std::string depth = path + ".depth-part";
  write_image_file(image, encoded, d, opt, depth);
  std::string err = make_shadow_file(depth, path);
  std::error_code ec;
  std::filesystem::remove(depth, ec);
  if (!err.empty()) throw std::runtime_error(path + ": " + err);
}

std::vector<DisplaySpec> displays_or_default(const Options& options, const std::string& stem) {
  std::vector<DisplaySpec> d = options.displays;
  if (d.empty()) {
    DisplaySpec def;
    def.name = stem + ".tif";
    def.type = "file";
    def.mode = "rgba";
    d.push_back(def);
  }
  return d;
}

namespace {

// The file from its rows in the file's own type: `rows` fills rows [y0, y1); `whole`, when
// given, holds them all already. Plain TIFFs and flat EXRs without OpenImageIO (tiff_writer.h,
// exr_writer.h): a frame that reads no map never loads it. A plain TIFF is encoded strip by
// strip as it is deflated; the others take the whole image at once.
std::string write_rows(const DisplayEncoder& enc, const std::string& path, const TiffRows& rows,
                       const void* whole) {
  const ImageFileSpec& spec = enc.spec();
  if (enc.format() == "tiff" && native_tiff_supports(spec)) return write_tiff(path, spec, rows);
  std::vector<float> pixels;
  if (!whole) {
    pixels.resize((enc.row_bytes() * spec.height + 3) / 4);
    rows(0, spec.height, pixels.data());
    whole = pixels.data();
  }
  if (enc.format() == "openexr" && native_exr_supports(spec))
    return write_exr(path, spec, static_cast<const float*>(whole));
  return oiio().write_image(path, enc.format(), spec, whole);
}

void write_image_file(const FrameImage& image, const EncodedDisplay* encoded, const DisplaySpec& d,
                      const Options& opt, const std::string& path) {
  if (display_aov_floats({d}) > image.aov_floats())
    throw std::runtime_error(path + ": the frame holds no values of the variables of mode \"" +
                             d.mode + "\"");
  std::string err;
  if (encoded) {
    const DisplayEncoder& enc = encoded->encoder();
    auto rows = [&](int y0, int y1, void* dst) {
      std::copy(encoded->rows(y0), encoded->rows(y1), static_cast<uint8_t*>(dst));
    };
    err = write_rows(enc, path, rows, encoded->rows(0));
  } else {
    if (!image.has_floats())
      throw std::runtime_error(path + ": the frame was encoded for other files than this one");
    const DisplayEncoder enc(d, opt, image.rect(), image.aov_floats(), path);
    const PixelView whole{image.rect(), image.rgba().data(),
                          image.z().empty() ? nullptr : image.z().data(), image.aov().data(),
                          image.aov_floats()};
    auto rows = [&](int y0, int y1, void* dst) { enc.encode(whole, y0, y1, dst); };
    err = write_rows(enc, path, rows, nullptr);
  }
  if (!err.empty()) throw std::runtime_error(path + ": " + err);
}

}  // namespace

}  // namespace reyes
