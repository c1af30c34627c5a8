// Deep OpenEXR output straight from the A-buffer (Display "deepexr"): deep pixels against
// hand-computed cases, flattening that gives back the box-filtered composite exactly (also
// with matte and coloured opacity, and past limit "deepsamples"), tiles carrying them on the
// wire and refusing malformed ones, and a rendered frame read back with OpenEXR: flattened,
// it is the flat image of the same run, and its depths are those of the geometry.
#include <ImfDeepImage.h>
#include <ImfDeepImageIO.h>
#include <ImfHeader.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "common/image/image_writer.h"
#include "common/image/tile_codec.h"
#include "common/reyes/deep_resolve.h"
#include "tests/shader_scene.h"

namespace reyes {
namespace {

using Layers = std::vector<std::vector<SampleLayer>>;
using Rgba = std::array<double, 4>;

SampleLayer layer(float z, Color C, Color O, bool matte = false) { return {z, C, O, matte}; }

// The pixel as resolve() makes it with a box filter: each sample composited front to back,
// then the mean (alpha: the mean of the channels' opacities).
Rgba box_composite(const Layers& samples) {
  Rgba sum{0, 0, 0, 0};
  for (const auto& list : samples) {
    Color T(1.0f);
    for (const SampleLayer& L : list) {
      if (!L.matte) {
        const Color c = T * L.C, a = T * L.O;
        sum[0] += c.r, sum[1] += c.g, sum[2] += c.b, sum[3] += (a.r + a.g + a.b) / 3.0;
      }
      T *= Color(1.0f) - L.O;
    }
  }
  for (double& v : sum) v /= static_cast<double>(samples.size());
  return sum;
}

// OpenEXR's flattening of one pixel's samples (sorted by depth): "over", front to back,
// colour channel c through its own alpha (AR AG AB), alpha through A.
Rgba flatten(const float* s, uint32_t n) {
  Rgba out{0, 0, 0, 0};
  std::array<double, 4> T{1, 1, 1, 1};
  const int alpha_of[4] = {kDeepAR, kDeepAG, kDeepAB, kDeepA};
  for (uint32_t k = 0; k < n; ++k, s += kDeepChannels) {
    for (int c = 0; c < 3; ++c) out[c] += T[c] * s[kDeepR + c];
    for (int c = 0; c < 4; ++c) T[c] *= 1.0 - s[alpha_of[c]];
  }
  out[3] = 1.0 - T[3];
  return out;
}

void expect_near(const Rgba& a, const Rgba& b, double eps, const std::string& what) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], eps) << what << " channel " << c;
}

TEST(DeepPixel, TwoHalfCoveringOpaqueFragments) {
  // Two of four samples see red at depth 1, the other two green at depth 2.
  Layers px = {{layer(1, {1, 0, 0}, Color(1))},
               {layer(2, {0, 1, 0}, Color(1))},
               {layer(1, {1, 0, 0}, Color(1))},
               {layer(2, {0, 1, 0}, Color(1))}};
  std::vector<float> out;
  ASSERT_EQ(deep_pixel(px, 1024, out), 2u);
  const float* s = out.data();
  // The front half covers the pixel by half; the green behind is all that is left of it.
  EXPECT_FLOAT_EQ(s[kDeepZ], 1.0f);
  EXPECT_FLOAT_EQ(s[kDeepZBack], 1.0f);
  EXPECT_FLOAT_EQ(s[kDeepA], 0.5f);
  EXPECT_FLOAT_EQ(s[kDeepR], 0.5f);
  EXPECT_FLOAT_EQ(s[kDeepG], 0.0f);
  s += kDeepChannels;
  EXPECT_FLOAT_EQ(s[kDeepZ], 2.0f);
  EXPECT_FLOAT_EQ(s[kDeepA], 1.0f);
  EXPECT_FLOAT_EQ(s[kDeepG], 1.0f);
  EXPECT_FLOAT_EQ(s[kDeepR], 0.0f);
  expect_near(flatten(out.data(), 2), {0.5, 0.5, 0, 1}, 1e-7, "flattened");
}

TEST(DeepPixel, HalfTransparentLayerOverAnOpaqueOne) {
  // Premultiplied colour (0.4, 0.2, 0) at 50% opacity, over opaque blue.
  const std::vector<SampleLayer> list = {layer(1, {0.4f, 0.2f, 0}, Color(0.5f)),
                                         layer(3, {0, 0, 1}, Color(1))};
  Layers px(4, list);
  std::vector<float> out;
  ASSERT_EQ(deep_pixel(px, 1024, out), 2u);
  EXPECT_FLOAT_EQ(out[kDeepA], 0.5f);
  EXPECT_FLOAT_EQ(out[kDeepR], 0.4f);
  EXPECT_FLOAT_EQ(out[kDeepG], 0.2f);
  const float* s = out.data() + kDeepChannels;
  EXPECT_FLOAT_EQ(s[kDeepZ], 3.0f);
  EXPECT_FLOAT_EQ(s[kDeepA], 1.0f);
  EXPECT_FLOAT_EQ(s[kDeepB], 1.0f);
  expect_near(flatten(out.data(), 2), {0.4, 0.2, 0.5, 1}, 1e-7, "flattened");
  expect_near(flatten(out.data(), 2), box_composite(px), 1e-7, "against the box composite");
}

TEST(DeepPixel, NothingBehindAnOpaquePixelAndNothingForAMatte) {
  // All samples opaque at depth 1: what lies behind is not emitted. A matte surface adds no
  // sample; its hold-out is in the samples behind it.
  Layers opaque(4, {layer(1, {1, 1, 1}, Color(1)), layer(2, {1, 0, 0}, Color(1))});
  std::vector<float> out;
  EXPECT_EQ(deep_pixel(opaque, 1024, out), 1u);
  Layers matte(2, {layer(1, {0, 0, 0}, Color(0.5f), true), layer(2, {0, 1, 0}, Color(1))});
  out.clear();
  ASSERT_EQ(deep_pixel(matte, 1024, out), 1u);
  EXPECT_FLOAT_EQ(out[kDeepZ], 2.0f);
  expect_near(flatten(out.data(), 1), {0, 0.5, 0, 0.5}, 1e-7, "held out by half");
}

// Random pixels of up to 16 samples with up to 6 layers each (coloured opacity, mattes,
// equal depths, fully transparent glows): flattening gives the box composite.
Layers random_pixel(std::mt19937& rng) {
  std::uniform_int_distribution<int> nsamples(1, 16), nlayers(0, 6), depth(1, 8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Layers px(nsamples(rng));
  for (auto& list : px) {
    const int n = nlayers(rng);
    for (int k = 0; k < n; ++k) {
      const float pick = u(rng);
      Color O = pick < 0.2f   ? Color(1.0f)
                : pick < 0.3f ? Color(0.0f)
                              : Color(u(rng), u(rng), u(rng));
      if (pick > 0.8f) O = Color(O.r);  // grey
      const Color C = O * Color(u(rng), u(rng), u(rng)) + (pick < 0.3f ? Color(0.1f) : Color(0.0f));
      list.push_back(layer(static_cast<float>(depth(rng)), C, O, u(rng) < 0.1f));
    }
    std::stable_sort(list.begin(), list.end(),
                     [](const SampleLayer& a, const SampleLayer& b) { return a.z < b.z; });
  }
  return px;
}

TEST(DeepPixel, FlatteningIsTheBoxCompositeExactly) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 2000; ++trial) {
    const Layers px = random_pixel(rng);
    std::vector<float> out;
    const uint32_t n = deep_pixel(px, 1024, out);
    ASSERT_EQ(out.size(), size_t(n) * kDeepChannels);
    for (uint32_t k = 1; k < n; ++k)
      ASSERT_LT(out[(k - 1) * kDeepChannels + kDeepZ], out[k * kDeepChannels + kDeepZ]);
    expect_near(flatten(out.data(), n), box_composite(px), 1e-6, "trial " + std::to_string(trial));
  }
}

TEST(DeepPixel, PastTheLimitNeighboursMergeIntoVolumeSamplesThatFlattenTheSame) {
  std::vector<SampleLayer> list;
  for (int k = 0; k < 5; ++k) list.push_back(layer(1.0f + k, Color(0.1f * k), Color(0.3f)));
  const Layers px(1, list);
  std::vector<float> all, few;
  ASSERT_EQ(deep_pixel(px, 1024, all), 5u);
  ASSERT_EQ(deep_pixel(px, 2, few), 2u);
  expect_near(flatten(few.data(), 2), flatten(all.data(), 5), 1e-6, "merged");
  EXPECT_FLOAT_EQ(few[kDeepZ], 1.0f);
  EXPECT_FLOAT_EQ(few[kDeepZBack], 3.0f);  // runs of three: 1..3, then 4..5
  EXPECT_FLOAT_EQ(few[kDeepChannels + kDeepZ], 4.0f);
  EXPECT_FLOAT_EQ(few[kDeepChannels + kDeepZBack], 5.0f);
}

Tile deep_tile() {
  Tile t;
  t.rect = {4, 6, 6, 7};  // two pixels
  t.rgba.assign(8, 0.5f);
  t.z.assign(2, 3.0f);
  t.deep.rect = t.rect;
  t.deep.counts = {2, 0};
  for (int k = 0; k < 2 * kDeepChannels; ++k) t.deep.samples.push_back(0.125f * k);
  return t;
}

TEST(DeepTile, CodecCarriesDeepPixelsAndOnlyWhenAsked) {
  const Tile t = deep_tile();
  std::string err;
  auto back = decode_tile(encode_tile(t), 2, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->deep.rect, t.rect);
  EXPECT_EQ(back->deep.counts, t.deep.counts);
  EXPECT_EQ(back->deep.samples, t.deep.samples);
  EXPECT_EQ(back->rgba, t.rgba);
  // Without deep pixels a tile is the version 2 tile it always was.
  Tile flat = t;
  flat.deep = {};
  const std::string bytes = encode_tile(flat);
  EXPECT_EQ(bytes[4], 2);
  EXPECT_EQ(bytes.size(), 24u + 2 * 20 + 4);
  back = decode_tile(bytes, 2, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_TRUE(back->deep.empty());
}

// The offset of the deep section in a tile of `pixels` pixels without AOVs.
size_t deep_offset(size_t pixels) { return 24 + pixels * 20 + 4; }

void put32_at(std::string& s, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[off + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

TEST(DeepTile, MalformedDeepPixelsAreRefused) {
  const std::string good = encode_tile(deep_tile());
  const size_t off = deep_offset(2);
  std::string err;
  ASSERT_TRUE(decode_tile(good, 2, &err)) << err;
  // A sample count that does not match the floats that follow (one too many, one too few).
  for (uint32_t count : {3u, 1u}) {
    std::string bad = good;
    put32_at(bad, off + 4, count);
    EXPECT_FALSE(decode_tile(bad, 2, &err)) << count;
    EXPECT_NE(err.find("deep"), std::string::npos) << err;
  }
  // A count past the limit (whose floats would be 2^40 bytes) is refused before allocating.
  std::string huge = good;
  put32_at(huge, off + 4, 0xffffffffu);
  EXPECT_FALSE(decode_tile(huge, 2, &err));
  EXPECT_NE(err.find("too many samples"), std::string::npos) << err;
  // Counts that add up past 2^32 in total, each within the limit.
  std::string wrap = good;
  put32_at(wrap, off + 4, kMaxDeepSamplesPerPixel);
  put32_at(wrap, off + 8, kMaxDeepSamplesPerPixel);
  EXPECT_FALSE(decode_tile(wrap, 2, &err));
  // Another channel count, a truncated tile, trailing garbage.
  std::string chans = good;
  put32_at(chans, off, kDeepChannels + 1);
  EXPECT_FALSE(decode_tile(chans, 2, &err));
  EXPECT_FALSE(decode_tile(good.substr(0, good.size() - 1), 2, &err));
  EXPECT_FALSE(decode_tile(good.substr(0, off + 6), 2, &err));
  EXPECT_FALSE(decode_tile(good + "xxxx", 2, &err));
}

// A 64 x 64 orthographic frame: an opaque blue plane at depth 7 over the whole screen, a
// half-transparent (coloured opacity) red plane at depth 5 over its left part, an opaque
// green sphere around depth 6 and a matte plane at depth 6.5 in the lower right; box-filtered
// 4 x 4 samples. Both a flat and a deep display.
std::string deep_scene(const std::string& extra = "") {
  return "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
         "PixelSamples 4 4\nPixelFilter \"box\" 1 1\n" +
         extra +
         "Display \"flat.exr\" \"openexr\" \"rgba\"\n"
         "Display \"+deep.exr\" \"deepexr\" \"rgba\"\nWorldBegin\nSurface \"constant\"\n"
         "AttributeBegin\nColor 0 0 1\n"
         "Patch \"bilinear\" \"P\" [-1 1 7  1 1 7  -1 -1 7  1 -1 7]\nAttributeEnd\n"
         "AttributeBegin\nColor 1 0.5 0.25\nOpacity 0.5 0.3 0.7\n"
         "Patch \"bilinear\" \"P\" [-1 1 5  0.3 1 5  -1 -1 5  0.3 -1 5]\nAttributeEnd\n"
         "AttributeBegin\nColor 0 1 0\nTranslate 0.4 0.4 6\nSphere 0.4 -0.4 0.4 360\nAttributeEnd\n"
         "AttributeBegin\nMatte 1\n"
         "Patch \"bilinear\" \"P\" [0.1 -0.2 6.5  0.9 -0.2 6.5  0.1 -0.9 6.5  0.9 -0.9 6.5]\n"
         "AttributeEnd\nWorldEnd\n";
}

// Renders deep_scene and writes both displays into the scene's folder.
void render_and_write(test::ShaderScene& sc, std::optional<int> bucket = {}) {
  auto fr = sc.render_frame_of(deep_scene(), bucket);
  ASSERT_TRUE(fr);
  const Options& o = sc.frame_options();
  ASSERT_EQ(o.displays.size(), 2u);
  for (size_t i = 0; i < o.displays.size(); ++i)
    write_display(fr->image, i, o.displays[i], o, (sc.dir() / o.displays[i].name).string());
}

TEST(DeepImage, FlattenedDeepExrIsTheFlatImageAndItsDepthsAreTheGeometrys) {
  test::ShaderScene sc;
  render_and_write(sc);
  Imf::DeepImage deep;
  Imf::Header header;
  Imf::loadDeepImage((sc.dir() / "deep.exr").string(), header, deep);
  const Imf::DeepImageLevel& level = deep.level();
  const Imath::Box2i win = deep.dataWindow();
  ASSERT_EQ(win.max.x - win.min.x + 1, 64);
  ASSERT_EQ(win.max.y - win.min.y + 1, 64);
  // Coloured opacity: the per-channel alphas are in the file.
  for (const char* name : {"R", "G", "B", "A", "AR", "AG", "AB", "Z", "ZBack"})
    ASSERT_TRUE(level.findTypedChannel<float>(name)) << name;
  auto in = OIIO::ImageInput::open((sc.dir() / "flat.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<float> flat(size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, flat.data()));
  const char* names[kDeepChannels] = {"Z", "ZBack", "R", "G", "B", "A", "AR", "AG", "AB"};
  double worst = 0;
  size_t samples = 0, z_checked = 0;
  for (int y = win.min.y; y <= win.max.y; ++y)
    for (int x = win.min.x; x <= win.max.x; ++x) {
      const uint32_t n = level.sampleCounts()(x, y);
      samples += n;
      std::vector<float> s(size_t(n) * kDeepChannels);
      for (int c = 0; c < kDeepChannels; ++c) {
        const float* v = level.typedChannel<float>(names[c])(x, y);
        for (uint32_t k = 0; k < n; ++k) s[k * kDeepChannels + c] = v[k];
      }
      const Rgba f = flatten(s.data(), n);
      const float* want = &flat[(size_t(y) * spec.width + x) * spec.nchannels];
      for (int c = 0; c < 4; ++c) {
        const double d = std::abs(f[c] - want[spec.channelindex(std::string(1, "RGBA"[c]))]);
        worst = std::max(worst, d);
        EXPECT_LT(d, 1e-5) << "pixel " << x << "," << y << " channel " << c;
      }
      // Depths: the planes' exactly; the sphere's front half between 5.6 and 6.
      const float sx = -1.0f + (x + 0.5f) / 32.0f, sy = 1.0f - (y + 0.5f) / 32.0f;
      const bool near_sphere = std::hypot(sx - 0.4f, sy - 0.4f) < 0.45f;
      for (uint32_t k = 0; k < n; ++k) {
        const float z = s[k * kDeepChannels + kDeepZ];
        EXPECT_EQ(z, s[k * kDeepChannels + kDeepZBack]);
        const bool plane = std::abs(z - 5.0f) < 1e-5f || std::abs(z - 7.0f) < 1e-5f;
        EXPECT_TRUE(plane || (near_sphere && z > 5.59f && z < 6.0001f))
            << "pixel " << x << "," << y << " depth " << z;
        ++z_checked;
      }
      if (!near_sphere && sx > -0.95f && sx < 0.25f && sy > -0.15f) {
        EXPECT_GE(n, 2u) << "pane and floor at " << x << "," << y;
      }
    }
  EXPECT_GT(z_checked, 4096u);
  std::printf("deep.exr: %zu samples over 4096 pixels, %lld bytes; worst flattening error %.3g\n",
              samples, static_cast<long long>(std::filesystem::file_size(sc.dir() / "deep.exr")),
              worst);
}

TEST(DeepImage, SameDeepPixelsAtAnyBucketSize) {
  test::ShaderScene a, b;
  auto fa = a.render_frame_of(deep_scene(), 8);
  auto fb = b.render_frame_of(deep_scene(), 64);
  ASSERT_TRUE(fa && fb);
  const DeepPixels da = fa->image.deep(), db = fb->image.deep();
  ASSERT_FALSE(da.empty());
  EXPECT_EQ(da.counts, db.counts);
  EXPECT_EQ(da.samples, db.samples);
}

TEST(DeepImage, OnlyAFrameWithADeepDisplayKeepsDeepPixels) {
  test::ShaderScene sc;
  std::string rib = deep_scene();
  rib.replace(rib.find("Display \"+deep.exr\" \"deepexr\" \"rgba\"\n"),
              std::string("Display \"+deep.exr\" \"deepexr\" \"rgba\"\n").size(), "");
  auto fr = sc.render_frame_of(rib, 16);
  ASSERT_TRUE(fr);
  EXPECT_FALSE(wants_deep(sc.frame_options().displays));
  EXPECT_TRUE(fr->image.deep().empty());
}

}  // namespace
}  // namespace reyes
