// Arbitrary output variables (a Display whose mode names a variable): values with known
// answers (the analytic normal of a sphere, a shader's output parameter as a linear function
// of s), how files quantize them, compositing through a transparent layer, the same bytes at
// any bucket size, a variable of unknown type, and tiles carrying them on the wire.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/image/image_writer.h"
#include "common/image/tile_codec.h"
#include "tests/shader_scene.h"

namespace reyes {
namespace {

using test::ShaderScene;

constexpr int kSize = 32;

// An orthographic camera over [-1,1]^2, box-filtered pixels of 4x4 samples: a value linear
// over a pixel averages to its value at the pixel centre.
std::string header(const std::string& displays) {
  return "Format 32 32 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
         "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nHider \"hidden\" \"jitter\" 0\nDisplay "
         "\"beauty.tif\" \"file\" \"rgba\"\n" +
         displays + "\nWorldBegin\n";
}

// Screen position of pixel (x, y)'s centre (y up).
float screen_x(int x) { return -1.0f + (x + 0.5f) * 2.0f / kSize; }
float screen_y(int y) { return 1.0f - (y + 0.5f) * 2.0f / kSize; }

const float* aov_at(const FrameImage& im, int x, int y) {
  return &im.aov()[(size_t(y) * im.rect().width() + x) * im.aov_floats()];
}

// The AOV channel of the frame's display of one variable.
const AovChannel* display_named(const Options& o, const std::string& name) {
  for (const DisplaySpec& d : o.displays)
    if (d.aov.size() == 1 && d.aov[0].name == name) return &d.aov[0];
  return nullptr;
}

TEST(Aov, NormalOfASphereIsTheAnalyticNormal) {
  ShaderScene sc;
  auto fr =
      sc.render_frame_of(header("Display \"+n.tif\" \"file\" \"N\"") +
                         "Surface \"constant\"\nTranslate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n");
  ASSERT_TRUE(fr);
  const AovChannel* d = display_named(sc.frame_options(), "N");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->components, 3);
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float sx = screen_x(x), sy = screen_y(y), r2 = sx * sx + sy * sy;
      if (r2 > 0.7f) continue;  // pixels on the silhouette mix the sphere with nothing
      // The camera looks down +z: the visible point's outward normal faces it.
      const Vec3 want = glm::normalize(Vec3(sx, sy, -std::sqrt(1.0f - r2)));
      const float* n = aov_at(fr->image, x, y) + d->offset;
      const Vec3 got(n[0], n[1], n[2]);
      ASSERT_GT(glm::length(got), 0.0f) << x << "," << y;
      EXPECT_GT(glm::dot(glm::normalize(got), want), 0.999f) << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 500);
}

const char* kMyval =
    "surface myval(output varying float myval = 0; float scale = 2;) {\n"
    "  myval = scale * s; Oi = Os; Ci = Os * Cs;\n}\n";

// A bilinear patch over the whole screen: s runs 0..1 left to right.
const char* kScreenPatch = "Patch \"bilinear\" \"P\" [-1 1 5  1 1 5  -1 -1 5  1 -1 5]\n";

TEST(Aov, ShaderOutputParameterIsItsValue) {
  ShaderScene sc;
  sc.write("myval.sl", kMyval);
  auto fr = sc.render_frame_of(header("Display \"+m.tif\" \"file\" \"float myval\"") +
                               "Surface \"myval\"\n" + kScreenPatch + "WorldEnd\n");
  ASSERT_TRUE(fr);
  const AovChannel* d = display_named(sc.frame_options(), "myval");
  ASSERT_TRUE(d);
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float want = 2.0f * (screen_x(x) + 1.0f) / 2.0f;
      worst = std::max(worst, double(std::abs(aov_at(fr->image, x, y)[d->offset] - want)));
    }
  EXPECT_LT(worst, 1e-4);
}

TEST(Aov, SeveralDisplaysShareTheSamplesAndKeepTheirOwnValues) {
  ShaderScene sc;
  sc.write("myval.sl", kMyval);
  auto fr =
      sc.render_frame_of(header("Display \"+m.tif\" \"file\" \"float myval\"\n"
                                "Display \"+cs.tif\" \"file\" \"Cs\"\n"
                                "Display \"+t.tif\" \"file\" \"t\"") +
                         "Color 0.25 0.5 1\nSurface \"myval\"\n" + kScreenPatch + "WorldEnd\n");
  ASSERT_TRUE(fr);
  const Options& o = sc.frame_options();
  ASSERT_EQ(o.aov_floats(), 5);
  const AovChannel *cs = display_named(o, "Cs"), *t = display_named(o, "t");
  ASSERT_TRUE(cs && t);
  for (int y : {3, 17, 30}) {
    const float* v = aov_at(fr->image, 9, y);
    EXPECT_NEAR(v[cs->offset + 0], 0.25f, 1e-6);
    EXPECT_NEAR(v[cs->offset + 1], 0.5f, 1e-6);
    EXPECT_NEAR(v[cs->offset + 2], 1.0f, 1e-6);
    // The patch's t runs top (0) to bottom (1).
    EXPECT_NEAR(v[t->offset], (1.0f - screen_y(y)) / 2.0f, 1e-4);
  }
}

// The pixel at (x, y) of an 8-bit image file, channel c.
int file_pixel(const std::string& path, int x, int y, int c) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  if (!in) return -1;
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8) << path;
  std::vector<unsigned char> px(size_t(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, px.data());
  return px[(size_t(y) * spec.width + x) * spec.nchannels + c];
}

TEST(Aov, FilesQuantizeByTheirDisplayOrByQuantizeOfTheVariable) {
  ShaderScene sc;
  sc.write(
      "half.sl",
      "surface half(output varying float myval = 0;) { myval = 0.5; Oi = Os; Ci = Os * Cs; }\n");
  auto fr = sc.render_frame_of(
      "Quantize \"Cs\" 255 0 255 0\n" +
      header("Display \"+m.tif\" \"file\" \"float myval\" \"quantize\" [128 255 0 255] "
             "\"float dither\" [0]\nDisplay \"+cs.tif\" \"file\" \"Cs\"\n"
             "Display \"+f.tif\" \"file\" \"float myval\"") +
      "Color 1 0.5 0\nSurface \"half\"\n" + kScreenPatch + "WorldEnd\n");
  ASSERT_TRUE(fr);
  const Options& o = sc.frame_options();
  for (const DisplaySpec& d : o.displays) {
    if (!d.is_aov()) continue;
    write_display(fr->image, &d - o.displays.data(), d, o, (sc.dir() / d.name).string());
  }
  // [zero one min max] = [128 255 0 255]: 128 + 0.5 * 127 = 191.5, rounded up.
  EXPECT_EQ(file_pixel((sc.dir() / "m.tif").string(), 5, 5, 0), 192);
  // Quantize "Cs" 255 0 255 0 (no dither): 255, 127.5 -> 128, 0.
  EXPECT_EQ(file_pixel((sc.dir() / "cs.tif").string(), 5, 5, 0), 255);
  EXPECT_EQ(file_pixel((sc.dir() / "cs.tif").string(), 5, 5, 1), 128);
  EXPECT_EQ(file_pixel((sc.dir() / "cs.tif").string(), 5, 5, 2), 0);
  // No quantization given for the variable: floats, as PRMan writes AOVs.
  auto in = OIIO::ImageInput::open((sc.dir() / "f.tif").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(in->spec().nchannels, 1);
  std::vector<float> row(static_cast<size_t>(in->spec().width));  // a scanline of one channel
  ASSERT_TRUE(in->read_scanline(3, 0, OIIO::TypeDesc::FLOAT, row.data()));
  EXPECT_FLOAT_EQ(row[5], 0.5f);
}

TEST(Aov, SeveralVariablesInOneMultiChannelExr) {
  ShaderScene sc;
  sc.write("myval.sl", kMyval);
  auto fr =
      sc.render_frame_of(header("Display \"+multi.exr\" \"openexr\" \"rgba, N,float myval\"") +
                         "Surface \"myval\"\nTranslate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n");
  ASSERT_TRUE(fr);
  const Options& o = sc.frame_options();
  ASSERT_EQ(o.displays.size(), 2u);
  const DisplaySpec& d = o.displays[1];
  EXPECT_EQ(d.mode, "rgba");
  ASSERT_EQ(d.aov.size(), 2u);
  const std::string path = (sc.dir() / "multi.exr").string();
  write_display(fr->image, 1, d, o, path);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  // OpenEXR keeps channels by name (in its own order): find each one by its name.
  std::vector<std::string> names = spec.channelnames;
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "N.B", "N.G", "N.R", "R", "myval"}));
  std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data()));
  const int x = 16, y = 12;
  auto file = [&](const std::string& name) {
    const int c = spec.channelindex(name);
    EXPECT_GE(c, 0) << name;
    return c < 0 ? NAN : px[(size_t(y) * spec.width + x) * spec.nchannels + c];
  };
  // Each channel holds the frame's own values: rgba, then each variable's floats.
  const size_t p = size_t(y) * kSize + x;
  const char* rgba[] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(file(rgba[c]), fr->image.rgba()[p * 4 + c]);
  const float* aov = aov_at(fr->image, x, y);
  const char* n[] = {"N.R", "N.G", "N.B"};
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(file(n[c]), aov[d.aov[0].offset + c]);
  EXPECT_FLOAT_EQ(file("myval"), aov[d.aov[1].offset]);
  EXPECT_GT(file("myval"), 0.0f);
}

TEST(Aov, TransparentLayersCompositeLikeCi) {
  ShaderScene sc;
  sc.write("val.sl",
           "surface val(float k = 0; output varying float myval = 0;) {\n"
           "  myval = k; Oi = Os; Ci = Os * Cs;\n}\n");
  auto fr = sc.render_frame_of(header("Display \"+m.tif\" \"file\" \"float myval\"") +
                               "AttributeBegin\nOpacity 0.5 0.5 0.5\nSurface \"val\" \"k\" 1\n"
                               "Patch \"bilinear\" \"P\" [-1 1 4  1 1 4  -1 -1 4  1 -1 4]\n"
                               "AttributeEnd\nSurface \"val\" \"k\" 0.25\n" +
                               kScreenPatch + "WorldEnd\n");
  ASSERT_TRUE(fr);
  // Taken as premultiplied, as Ci is: front + (1 - Oi front) * back.
  EXPECT_NEAR(aov_at(fr->image, 16, 16)[0], 1.0f + 0.5f * 0.25f, 1e-5);
  // The colour went the same way (alpha 1 behind a half-opaque layer).
  EXPECT_NEAR(fr->image.rgba()[(16 * kSize + 16) * 4 + 3], 1.0f, 1e-5);
}

TEST(Aov, SameBytesForAnyBucketSize) {
  const std::string rib =
      header("Display \"+n.tif\" \"file\" \"N\"\nDisplay \"+s.tif\" \"file\" \"s\"") +
      "Surface \"plastic\"\nLightSource \"distantlight\" 1\n"
      "Translate 0 0 5\nSphere 1 -1 1 360\nTranslate 0.4 0.3 -1\n"
      "Opacity 0.5 0.5 0.5\nSphere 0.3 -0.3 0.3 360\nWorldEnd\n";
  ShaderScene sc;
  auto a = sc.render_frame_of(rib, 8), b = sc.render_frame_of(rib, 32);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->image.aov_floats(), 4);
  EXPECT_TRUE(a->image.aov() == b->image.aov());
}

TEST(Aov, VariableOfUnknownTypeIsSkippedWithAWarning) {
  ShaderScene sc;
  std::vector<std::string> warnings;
  auto fr = sc.render_frame_of(header("Display \"+x.tif\" \"file\" \"mystery\"") +
                                   "Surface \"constant\"\n" + kScreenPatch + "WorldEnd\n",
                               {}, &warnings);
  ASSERT_TRUE(fr);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("scene.rib:8"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("\"float mystery\""), std::string::npos) << warnings[0];
  EXPECT_EQ(sc.frame_options().displays.size(), 1u);
  EXPECT_EQ(fr->image.aov_floats(), 0);  // nothing kept for it
}

TEST(Aov, TilesCarryTheirValuesAndOldTilesStillDecode) {
  Tile t;
  t.rect = {0, 0, 2, 2};
  t.rgba.assign(16, 0.5f);
  t.z.assign(4, 3.0f);
  t.aov_floats = 3;
  for (int i = 0; i < 12; ++i) t.aov.push_back(0.1f * i);
  std::string err;
  auto back = decode_tile(encode_tile(t), 4, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->aov_floats, 3);
  EXPECT_EQ(back->aov, t.aov);
  // A version 1 tile (an older coordinator's data dir): rgba and z, no AOV count.
  std::string v1 = encode_tile(Tile{t.rect, t.rgba, t.z});
  v1.resize(v1.size() - 4);
  v1[4] = 1;
  back = decode_tile(v1, 4, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->aov_floats, 0);
  // An AOV count past the limit, or floats missing, is refused.
  std::string bad = encode_tile(t);
  bad[24 + 4 * 20] = static_cast<char>(0xff);
  EXPECT_FALSE(decode_tile(bad, 4, &err));
  EXPECT_FALSE(decode_tile(encode_tile(t).substr(0, 24 + 4 * 20 + 4 + 8), 4, &err));
}

}  // namespace
}  // namespace reyes
