// A frame's displays encoded tile by tile as the tiles arrive (FrameImage::for_displays) give
// the same files, byte for byte, as the frame's float pixels encoded whole; and the encoding
// itself against values worked out by hand.
#include "common/image/display_encoder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include "common/image/frame_image.h"
#include "common/image/image_writer.h"

namespace reyes {
namespace {

// A tile over `r` of values that exercise the encoding: negative, above one, a NaN, depths
// that are infinite.
Tile random_tile(const PixelRect& r, int aov_floats, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-0.2f, 1.3f);
  Tile t;
  t.rect = r;
  t.rgba.resize(t.pixels() * 4);
  t.z.resize(t.pixels());
  t.aov_floats = aov_floats;
  t.aov.resize(t.pixels() * aov_floats);
  for (float& v : t.rgba) v = u(rng);
  for (float& v : t.z) v = u(rng) < 0.0f ? std::numeric_limits<float>::infinity() : 10.0f * u(rng);
  for (float& v : t.aov) v = u(rng);
  if (!t.rgba.empty()) t.rgba[1] = std::numeric_limits<float>::quiet_NaN();
  return t;
}

DisplaySpec display(const std::string& name, const std::string& type, const std::string& mode) {
  DisplaySpec d;
  d.name = name;
  d.type = type;
  d.mode = mode;
  return d;
}

// The displays of the comparison: every file type, value type, channel set and quantization
// path the encoder has.
std::vector<DisplaySpec> variants() {
  std::vector<DisplaySpec> v = {
      display("rgba8.tif", "file", "rgba"), display("rgb.tif", "tiff", "rgb"),
      display("a.tif", "file", "a"),        display("rgbaz.tif", "file", "rgbaz"),
      display("depth.z", "zfile", "rgba"),  display("rgba.exr", "file", "rgba"),
      display("rgba.png", "file", "rgba"),
  };
  DisplaySpec wide = display("rgba16.tif", "file", "rgba");
  wide.quantize = QuantizeSpec{65535.0f, 0.0f, 65535.0f, 0.5f};
  v.push_back(wide);
  DisplaySpec floats = display("float.tif", "file", "rgba");
  floats.quantize = QuantizeSpec{0.0f, 0.0f, 0.0f, 0.0f};
  v.push_back(floats);
  DisplaySpec offset = display("offset.tif", "file", "rgb");
  offset.quantize = QuantizeSpec{200.0f, 10.0f, 240.0f, 0.0f, 20.0f};
  v.push_back(offset);
  DisplaySpec plain = display("plain.tif", "file", "rgba");
  plain.string_params["compression"] = "none";
  v.push_back(plain);
  DisplaySpec aov = display("aov.tif", "file", "");
  aov.aov = {AovChannel{"N", 3, 0}};
  v.push_back(aov);
  DisplaySpec layers = display("layers.exr", "openexr", "rgba");
  layers.aov = {AovChannel{"N", 3, 0}, AovChannel{"myval", 1, 3}};
  v.push_back(layers);
  return v;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class DisplayEncoderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SOURCE_DATE_EPOCH", "1", 1);  // the same time stamp in both files
    dir_ = std::filesystem::temp_directory_path() /
           ("display_encoder_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(DisplayEncoderFiles, TilesPlacedInAnyOrderGiveTheWholeFramesBytes) {
  const PixelRect frame{5, 7, 5 + 37, 7 + 23};  // a crop window's offset, odd sizes
  const int aov_floats = 4;
  Options opt;
  opt.frame_number = 3;
  opt.gain = 1.25f;
  opt.gamma = 2.2f;
  std::vector<DisplaySpec> displays = variants();
  std::vector<DisplaySpec> named = displays;
  for (DisplaySpec& d : named) d.name = (dir_ / ("tiles-" + d.name)).string();
  FrameImage floats(frame, aov_floats, false, true);
  FrameImage encoded = FrameImage::for_displays(frame, aov_floats, named, opt);
  std::mt19937 rng(11);
  std::vector<Tile> tiles;
  for (int y = frame.y0; y < frame.y1; y += 6)
    for (int x = frame.x0; x < frame.x1; x += 8)
      tiles.push_back(random_tile({x, y, std::min(x + 8, frame.x1), std::min(y + 6, frame.y1)},
                                  aov_floats, rng));
  for (const Tile& t : tiles) floats.place(t);
  std::shuffle(tiles.begin(), tiles.end(), rng);
  for (Tile& t : tiles) encoded.place(std::move(t));
  EXPECT_FALSE(encoded.has_floats());  // no float pixels kept
  EXPECT_TRUE(encoded.rgba().empty());
  for (size_t i = 0; i < displays.size(); ++i) {
    const auto whole = dir_ / ("whole-" + displays[i].name);
    write_display(floats, i, displays[i], opt, whole.string());
    write_display(encoded, i, displays[i], opt, named[i].name);
    const std::string a = file_bytes(whole), b = file_bytes(named[i].name);
    EXPECT_FALSE(a.empty()) << displays[i].name;
    EXPECT_TRUE(a == b) << displays[i].name << ": the tiles' file differs from the frame's";
  }
}

TEST_F(DisplayEncoderFiles, AFileOfAnotherFormatThanTheEncodingIsRefused) {
  const PixelRect frame{0, 0, 4, 4};
  Options opt;
  std::vector<DisplaySpec> displays = {display((dir_ / "a.tif").string(), "file", "rgba")};
  FrameImage encoded = FrameImage::for_displays(frame, 0, displays, opt);
  std::mt19937 rng(3);
  encoded.place(random_tile(frame, 0, rng));
  EXPECT_THROW(write_display(encoded, 0, displays[0], opt, (dir_ / "a.exr").string()),
               std::runtime_error);
  EXPECT_NO_THROW(write_display(encoded, 0, displays[0], opt, (dir_ / "b.tif").string()));
}

// One pixel, encoded: what the quantization formula gives by hand.
std::vector<uint8_t> encode_pixel(const DisplaySpec& d, const Options& opt, const float rgba[4],
                                  float z) {
  const PixelRect r{2, 3, 3, 4};
  DisplayEncoder enc(d, opt, r, 0, d.name);
  std::vector<uint8_t> out(enc.row_bytes());
  enc.encode(PixelView{r, rgba, &z, nullptr, 0}, 0, 1, out.data());
  return out;
}

TEST(DisplayEncoder, QuantizesExposesAndClampsAsTheFormulaSays) {
  DisplaySpec d = display("x.tif", "file", "rgba");
  d.quantize = QuantizeSpec{255.0f, 0.0f, 255.0f, 0.0f};  // no dither
  Options opt;
  const float grey[4] = {0.5f, 0.25f, 2.0f, 0.5f};
  EXPECT_EQ(encode_pixel(d, opt, grey, 1.0f), (std::vector<uint8_t>{128, 64, 255, 128}));
  opt.gain = 2.0f;  // colour only, not alpha
  EXPECT_EQ(encode_pixel(d, opt, grey, 1.0f), (std::vector<uint8_t>{255, 128, 255, 128}));
  opt.gain = 1.0f;
  opt.gamma = 2.0f;  // 0.25 ^ (1/2) = 0.5
  EXPECT_EQ(encode_pixel(d, opt, grey, 1.0f)[1], 128);
  // With dither the value moves by at most half a step around the undithered one.
  d.quantize = QuantizeSpec{255.0f, 0.0f, 255.0f, 0.5f};
  opt.gamma = 1.0f;
  const float third[4] = {0.3f, 0.3f, 0.3f, 1.0f};
  for (uint8_t v : encode_pixel(d, opt, third, 1.0f)) {
    if (v == 255) continue;                     // alpha
    EXPECT_TRUE(v == 76 || v == 77) << int(v);  // 0.3 * 255 = 76.5
  }
}

TEST(DisplayEncoder, DepthIsRawFloatAndInfinityTheLargestFloat) {
  DisplaySpec d = display("x.z", "zfile", "");
  Options opt;
  const float rgba[4] = {0, 0, 0, 0};
  auto bytes = encode_pixel(d, opt, rgba, 3.5f);
  ASSERT_EQ(bytes.size(), sizeof(float));
  float v;
  std::memcpy(&v, bytes.data(), sizeof v);
  EXPECT_EQ(v, 3.5f);
  bytes = encode_pixel(d, opt, rgba, std::numeric_limits<float>::infinity());
  std::memcpy(&v, bytes.data(), sizeof v);
  EXPECT_EQ(v, std::numeric_limits<float>::max());
}

}  // namespace
}  // namespace reyes
