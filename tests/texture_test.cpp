// Texture maps through the texture layer, with known answers: texels seen head-on come back
// exactly; filtering at a grazing angle is far closer to a supersampled reference than point
// sampling; bump() tilts the normal as displacing by the height would, and filters; a cube of
// six flat faces gives its colours along the six world axes, each face in RenderMan's
// orientation, and a lat-long map its regions; a shadow map of a
// square occluder shadows the square's area, blur widens its edge, bias removes acne; missing
// and damaged maps warn once and give the fill value; Make* requests fail with file:line.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "common/core/math.h"
#include "common/image/image_writer.h"
#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"
#include "common/texture/texture_layer.h"

namespace reyes {
namespace {

namespace fs = std::filesystem;

// A scene folder (shaders and maps beside the RIB), rendered as `reyes render --local` does:
// Make* requests run while the RIB is read and one texture layer serves the render. The same
// shape as sl_image_test's ShaderScene, with the texture layer's warnings collected.
class TextureScene {
 public:
  TextureScene()
      : dir_(fs::temp_directory_path() /
             ("texture_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++))) {
    fs::create_directories(dir_);
  }
  ~TextureScene() { fs::remove_all(dir_); }
  const fs::path& dir() const { return dir_; }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }

  struct Image {
    int w = 0, h = 0;
    std::vector<float> rgba;
    float at(int x, int y, int c) const { return rgba[(size_t(y) * w + x) * 4 + c]; }
  };
  // Renders; `errors` (if given) receives the build errors instead of failing the test.
  Image render(const std::string& rib, std::vector<std::string>* errors = nullptr) {
    write("scene.rib", rib);
    diag_ = std::make_unique<Diagnostics>();
    diag_->set_quiet(true);
    BuildResult r = load_rib_file(dir_ / "scene.rib", *diag_, MakeFiles::Write);
    if (errors) {
      *errors = r.errors;
      if (!r.ok()) return {};
    }
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0]);
    if (!r.ok() || r.frames.empty()) return {};
    TextureLayer layer(diag_.get());
    RenderSettings s;
    s.threads = 2;
    s.textures = &layer;
    FrameResult fr = render_frame(*r.frames[0], s);
    return {fr.image.rect().width(), fr.image.rect().height(), fr.image.rgba()};
  }
  // Renders every frame in order as `reyes render --local` does: each frame's Displays are
  // written into the folder, then the Make* requests that read them run. The last frame's
  // image comes back.
  Image render_passes(const std::string& rib) {
    write("scene.rib", rib);
    diag_ = std::make_unique<Diagnostics>();
    diag_->set_quiet(true);
    BuildResult r = load_rib_file(dir_ / "scene.rib", *diag_, MakeFiles::Write);
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0]);
    TextureLayer layer(diag_.get());
    RenderSettings s;
    s.threads = 2;
    s.textures = &layer;
    Image last;
    for (size_t f = 0; f < r.frames.size(); ++f) {
      FrameResult fr = render_frame(*r.frames[f], s);
      const auto& displays = r.frames[f]->options.displays;
      for (size_t i = 0; i < displays.size(); ++i)
        write_display(fr.image, i, displays[i], r.frames[f]->options,
                      (dir_ / displays[i].name).string());
      for (const PassMake& m : r.pass_makes)
        if (m.after_frames == static_cast<int>(f) + 1) {
          std::vector<std::string> in;
          for (const auto& i : m.inputs) in.push_back((dir_ / i.second).string());
          EXPECT_EQ(m.run(in), "");
          layer.invalidate(m.output);
        }
      last = {fr.image.rect().width(), fr.image.rect().height(), fr.image.rgba()};
    }
    return last;
  }
  std::vector<std::string> warnings() const {
    return diag_ ? diag_->warnings() : std::vector<std::string>{};
  }
  int warnings_with(const std::string& a, const std::string& b = "") const {
    int n = 0;
    for (const auto& w : warnings())
      n += w.find(a) != std::string::npos && w.find(b) != std::string::npos;
    return n;
  }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
  std::unique_ptr<Diagnostics> diag_;
};

// Writes a float image (channels interleaved) with optional matrix attributes.
void write_image(const fs::path& path, int w, int h, int nch, const std::vector<float>& px,
                 const std::vector<std::pair<std::string, std::array<float, 16>>>& matrices = {}) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << path;
  OIIO::ImageSpec spec(w, h, nch, OIIO::TypeFloat);
  for (const auto& [name, m] : matrices) spec.attribute(name, OIIO::TypeMatrix, m.data());
  ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeFloat, px.data()));
  ASSERT_TRUE(out->close());
}

// A checkerboard of `check`-texel squares, values lo and hi, grey.
std::vector<float> checker(int w, int h, int check, float lo, float hi) {
  std::vector<float> px(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[size_t(y) * w + x] = ((x / check + y / check) % 2) ? hi : lo;
  return px;
}

double rmse(const TextureScene::Image& a, const TextureScene::Image& b) {
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  double sum = 0;
  size_t n = 0;
  for (size_t k = 0; k < a.rgba.size() && k < b.rgba.size(); k += 4, ++n) {
    const double d = a.rgba[k] - b.rgba[k];
    sum += d * d;
  }
  return n ? std::sqrt(sum / n) : 1e9;
}

const char* kTexShader = R"(
surface tex(string name = ""; float width = 1; float rs = 1; float rt = 1; string filter = "box";
            float fill = 0) {
  Oi = 1;
  Ci = float texture(name, s * rs, t * rt, "filter", filter, "width", width, "fill", fill);
}
)";

TEST(Texture, HeadOnTexelsComeBackExactly) {
  TextureScene sc;
  const int W = 32;
  std::vector<float> px(size_t(W) * W);
  for (int y = 0; y < W; ++y)  // a checkerboard of single texels, each with its own value
    for (int x = 0; x < W; ++x)
      px[size_t(y) * W + x] = ((x + y) % 2 ? 0.75f : 0.25f) + 0.001f * ((x * 7 + y * 3) % 11);
  write_image(sc.dir() / "checker.tif", W, W, 1, px);
  sc.write("tex.sl", kTexShader);
  TextureScene::Image im = sc.render(R"(
MakeTexture "checker.tif" "checker.tex" "periodic" "periodic" "box" 1 1
Format 32 32 1
Projection "orthographic"
ScreenWindow -1 1 -1 1
PixelSamples 1 1
PixelFilter "box" 1 1
Hider "hidden" "jitter" [0]
Translate 0 0 1
WorldBegin
ShadingRate 0.25
Surface "tex" "name" "checker.tex"
Patch "bilinear" "P" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]
WorldEnd
)");
  ASSERT_EQ(im.w, W);
  double worst = 0;
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x)
      worst = std::max(worst, double(std::fabs(im.at(x, y, 0) - px[size_t(y) * W + x])));
  EXPECT_LT(worst, 1e-5);
  EXPECT_TRUE(sc.warnings().empty()) << sc.warnings()[0];
}

// A ground plane receding from a perspective camera, with many checks per pixel far away.
std::string grazing_scene(int samples, double shading_rate, double width) {
  return "Format 64 64 1\nProjection \"perspective\" \"fov\" [40]\nPixelSamples " +
         std::to_string(samples) + " " + std::to_string(samples) +
         "\nPixelFilter \"box\" 1 1\nTranslate 0 0 0\nWorldBegin\nShadingRate " +
         std::to_string(shading_rate) + "\nSurface \"tex\" \"name\" \"checker.tex\" \"width\" " +
         std::to_string(width) +
         " \"rs\" 8 \"rt\" 64 \"filter\" \"box\"\n"
         "Patch \"bilinear\" \"P\" [-8 -1 20  8 -1 20  -8 -1 1  8 -1 1]\nWorldEnd\n";
}

TEST(Texture, GrazingAngleFilteringDoesNotAlias) {
  TextureScene sc;
  write_image(sc.dir() / "checker.tif", 64, 64, 1, checker(64, 64, 8, 0.0f, 1.0f));
  sc.write("tex.sl", kTexShader);
  sc.write("make.rib",
           "MakeTexture \"checker.tif\" \"checker.tex\" \"periodic\" \"periodic\" \"box\" 1 1\n");
  const std::string make = "ReadArchive \"make.rib\"\n";
  TextureScene::Image filtered = sc.render(make + grazing_scene(1, 1.0, 1.0));
  TextureScene::Image point = sc.render(grazing_scene(1, 1.0, 0.0));
  TextureScene::Image reference =
      sc.render(grazing_scene(8, 1.0 / 64.0, 0.0));  // 64 samples a pixel
  ASSERT_EQ(filtered.w, 64);
  const double e_filtered = rmse(filtered, reference), e_point = rmse(point, reference);
  std::printf(
      "grazing checker RMSE against the 64x reference: filtered %.4f, point sampled %.4f (%.1fx)\n",
      e_filtered, e_point, e_point / e_filtered);
  EXPECT_LT(e_filtered * 2.5, e_point);  // measured: 0.054 against 0.18 (3.3x)
}

TEST(Texture, MissingMapWarnsOnceAndGivesTheFill) {
  TextureScene sc;
  sc.write("tex.sl", kTexShader);
  TextureScene::Image im = sc.render(R"(
Format 16 16 1
Projection "orthographic"
PixelFilter "box" 1 1
Translate 0 0 1
WorldBegin
Surface "tex" "name" "nothere.tex" "fill" 0.375
Patch "bilinear" "P" [-2 2 0  2 2 0  -2 -2 0  2 -2 0]
Translate 0 0 1
Patch "bilinear" "P" [-2 2 0  2 2 0  -2 -2 0  2 -2 0]
WorldEnd
)");
  ASSERT_EQ(im.w, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_FLOAT_EQ(im.at(x, y, 0), 0.375f);
  EXPECT_EQ(sc.warnings_with("nothere.tex"), 1);
  EXPECT_EQ(sc.warnings_with("nothere.tex", "not found (looked in " + sc.dir().string()), 1);
}

TEST(Texture, DamagedMapsWarnAndGiveTheFill) {
  TextureScene sc;
  sc.write("tex.sl", kTexShader);
  sc.write("garbage.tex", std::string("II*\0garbage that is not an image at all", 40));
  // A made texture cut short to an eighth: the tiles the lookup reads are gone (cut to a
  // third, the sanitizer build's lookup still found its tiles).
  write_image(sc.dir() / "big.tif", 256, 256, 1, checker(256, 256, 8, 0.0f, 1.0f));
  sc.render("MakeTexture \"big.tif\" \"big.tex\" \"black\" \"black\" \"box\" 1 1\n");
  const auto full = fs::file_size(sc.dir() / "big.tex");
  fs::resize_file(sc.dir() / "big.tex", full / 8);
  for (const char* name : {"garbage.tex", "big.tex"}) {
    TextureScene::Image im = sc.render(std::string(R"(
Format 16 16 1
Projection "orthographic"
Translate 0 0 1
WorldBegin
ShadingRate 4
Surface "tex" "name" ")") + name + R"(" "fill" 0.5
Patch "bilinear" "P" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]
WorldEnd
)");
    ASSERT_EQ(im.w, 16) << name;
    EXPECT_GE(sc.warnings_with(name), 1) << name;
    if (std::string(name) == "garbage.tex") {
      EXPECT_EQ(sc.warnings_with(name), 1);
      EXPECT_FLOAT_EQ(im.at(8, 8, 0), 0.5f);
    }
    for (float v : im.rgba) EXPECT_TRUE(std::isfinite(v));
  }
}

TEST(Texture, TextureInfoGivesResolutionTypeAndChannels) {
  TextureScene sc;
  write_image(sc.dir() / "wide.tif", 40, 24, 3, std::vector<float>(40 * 24 * 3, 0.5f));
  sc.write("info.sl", R"(
surface info(string name = "") {
  uniform float res[2] = {0, 0};
  uniform float ch = 0, ok = 0, there = 0, missing = 1;
  uniform string type = "";
  ok = textureinfo(name, "resolution", res);
  textureinfo(name, "channels", ch);
  textureinfo(name, "type", type);
  textureinfo(name, "exists", there);
  textureinfo("absent.tex", "exists", missing);
  Oi = 1;
  Ci = color(res[0] / 100 + ok, res[1] / 100 + ch, (type == "texture" ? 1 : 0) + there * 2 + missing * 4);
}
)");
  TextureScene::Image im = sc.render(R"(
MakeTexture "wide.tif" "wide.tex" "clamp" "clamp" "box" 1 1
Format 4 4 1
Projection "orthographic"
Translate 0 0 1
WorldBegin
Surface "info" "name" "wide.tex"
Patch "bilinear" "P" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]
WorldEnd
)");
  ASSERT_EQ(im.w, 4);
  EXPECT_NEAR(im.at(1, 1, 0), 1.40f, 1e-5);
  EXPECT_NEAR(im.at(1, 1, 1), 3.24f, 1e-5);
  EXPECT_NEAR(im.at(1, 1, 2), 3.0f, 1e-5);  // type "texture", exists, absent.tex does not
  EXPECT_EQ(sc.warnings_with("absent.tex"), 0);
  // Each Make* request's map says what it is.
  sc.write("kind.sl", R"(
surface kind(string name = ""; string want = "") {
  uniform string type = "";
  Oi = 1;
  Ci = textureinfo(name, "type", type) * (type == want ? 1 : 0.5);
}
)");
  for (auto [make, want] : std::vector<std::pair<std::string, std::string>>{
           {"MakeTexture \"wide.tif\" \"k.map\" \"clamp\" \"clamp\" \"box\" 1 1", "texture"},
           {"MakeBump \"wide.tif\" \"k.bump\" \"clamp\" \"clamp\" \"box\" 1 1", "bump"},
           {"MakeLatLongEnvironment \"wide.tif\" \"k.env\" \"box\" 1 1", "environment"}}) {
    // A name of its own each: OpenImageIO's cache is the process's.
    const std::string map = "k." + std::string(want == "texture" ? "map"
                                               : want == "bump"  ? "bump"
                                                                 : "env");
    TextureScene::Image k = sc.render(make +
                                      "\nFormat 4 4 1\nProjection \"orthographic\"\n"
                                      "Translate 0 0 1\nWorldBegin\nSurface \"kind\" \"name\" \"" +
                                      map + "\" \"want\" \"" + want +
                                      "\"\nPatch \"bilinear\" "
                                      "\"P\" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]\nWorldEnd\n");
    ASSERT_EQ(k.w, 4) << make;
    EXPECT_NEAR(k.at(1, 1, 0), 1.0f, 1e-6)
        << make << ": textureinfo type is not \"" << want << "\"";
  }
}

// A map carries no time of making: made again later from a picture with another file time
// (another worker's copy), its header is the same. (Its bytes can still differ: maketx leaves
// the part of an edge tile past the image as whatever memory held, OpenImageIO 2.4.)
TEST(Texture, AMadeMapCarriesNoTimeOfMaking) {
  TextureScene sc;
  write_image(sc.dir() / "pic.tif", 16, 8, 3, std::vector<float>(16 * 8 * 3, 0.25f));
  auto made_header = [&] {
    std::filesystem::remove(sc.dir() / "pic.tex");
    sc.render(
        "MakeTexture \"pic.tif\" \"pic.tex\" \"clamp\" \"clamp\" \"box\" 1 1\n"
        "Format 4 4 1\nWorldBegin\nWorldEnd\n");
    auto in = OIIO::ImageInput::open((sc.dir() / "pic.tex").string());
    EXPECT_TRUE(in);
    if (!in) return std::string();
    return std::string(in->spec().get_string_attribute("DateTime")) + " | " +
           std::string(in->spec().get_string_attribute("Software"));
  };
  const std::string first = made_header();
  EXPECT_EQ(first, "1970:01:01 00:00:00 | reyes-farm");
  std::filesystem::last_write_time(
      sc.dir() / "pic.tif", std::filesystem::file_time_type::clock::now() - std::chrono::hours(30));
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // and a later second
  EXPECT_EQ(made_header(), first);
}

TEST(Texture, MakeRequestsFailWithFileAndLine) {
  TextureScene sc;
  std::vector<std::string> errors;
  sc.render(
      "Format 4 4 1\nMakeTexture \"absent.tif\" \"x.tex\" \"periodic\" \"periodic\" \"box\" 1 1\n"
      "WorldBegin\nWorldEnd\n",
      &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("scene.rib:2: MakeTexture: cannot find \"absent.tif\""),
            std::string::npos)
      << errors[0];
  sc.write("notimage.tif", "this is text");
  sc.render(
      "MakeTexture \"notimage.tif\" \"x.tex\" \"periodic\" \"sideways\" \"box\" 1 "
      "1\nWorldBegin\nWorldEnd\n",
      &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("scene.rib:1: MakeTexture: unknown wrap mode \"sideways\""),
            std::string::npos)
      << errors[0];
  sc.render(
      "MakeBump \"absent.tif\" \"x.bump\" \"periodic\" \"periodic\" \"box\" 1 "
      "1\nWorldBegin\nWorldEnd\n",
      &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("scene.rib:1: MakeBump: cannot find \"absent.tif\""), std::string::npos)
      << errors[0];
  sc.render(
      "MakeTexture \"notimage.tif\" \"x.tex\" \"periodic\" \"clamp\" \"box\" 1 "
      "1\nWorldBegin\nWorldEnd\n",
      &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("scene.rib:1: MakeTexture: cannot read"), std::string::npos)
      << errors[0];
  write_image(sc.dir() / "plain.tif", 8, 8, 1, std::vector<float>(64, 1.0f));
  sc.render("MakeShadow \"plain.tif\" \"plain.shad\"\nWorldBegin\nWorldEnd\n", &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("scene.rib:1: MakeShadow: \"" + (sc.dir() / "plain.tif").string() +
                           "\" has no \"worldtocamera\""),
            std::string::npos)
      << errors[0];
  // Twice is harmless: the second run replaces the file.
  for (int k = 0; k < 2; ++k) {
    sc.render(
        "MakeTexture \"plain.tif\" \"sub/plain.tex\" \"periodic\" \"periodic\" \"box\" 1 "
        "1\nWorldBegin\nWorldEnd\n",
        &errors);
    EXPECT_TRUE(errors.empty()) << errors[0];
    EXPECT_TRUE(fs::is_regular_file(sc.dir() / "sub/plain.tex"));
  }
}

TEST(Texture, PlainImagesWorkWithANote) {
  TextureScene sc;
  write_image(sc.dir() / "flat.png", 8, 8, 1, std::vector<float>(64, 0.6f));
  sc.write("tex.sl", kTexShader);
  TextureScene::Image im = sc.render(R"(
Format 8 8 1
Projection "orthographic"
Translate 0 0 1
WorldBegin
Surface "tex" "name" "flat.png"
Patch "bilinear" "P" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]
WorldEnd
)");
  ASSERT_EQ(im.w, 8);
  EXPECT_NEAR(im.at(4, 4, 0), 0.6f, 3e-3);  // 8 bits
  EXPECT_EQ(sc.warnings_with("flat.png", "is a plain image"), 1);
}

// ---- bump(): the normal's change from a height map's slopes. A square seen head-on (s = u
// across it, t = v down it) with the height a s + b t: displacing the square by that height
// along its normal n tilts the normal to (-a/2, b/2, n.z) (the square is 2 units wide), which
// N + bump() must give in both call forms, from a MakeBump map and from a plain image.
const char* kBumpShader = R"(
surface bumped(string name = ""; float named = 1; float tilt = 1) {
  point d = named == 1 ? bump(name, N, dPdu, dPdv) : bump(name);
  vector b = normalize(N + tilt * d);
  Oi = 1;
  Ci = 0.5 + 0.5 * color(xcomp(b), ycomp(b), zcomp(b));
}
)";

// Height texels a (x + 1/2) / W + b (y + 1/2) / H of a W x H image: h = a s + b t.
std::vector<float> height_ramp(int W, int H, float a, float b) {
  std::vector<float> px;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) px.push_back(a * (x + 0.5f) / W + b * (y + 0.5f) / H);
  return px;
}

std::string bump_square(const std::string& map, int named, float tilt) {
  return "Format 32 32 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\nPixelSamples 1 1\n"
         "PixelFilter \"box\" 1 1\nTranslate 0 0 1\nWorldBegin\nSurface \"bumped\" \"name\" \"" +
         map + "\" \"named\" " + std::to_string(named) + " \"tilt\" " + std::to_string(tilt) +
         "\nPatch \"bilinear\" \"P\" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]\nWorldEnd\n";
}

// The largest difference over the square's inside (4 pixels in from its edges: nearer, the
// filter of the coarser MIP level reaches past the ramp's end) between the shaded normal and
// normalize(want).
double worst_normal(const TextureScene::Image& im, const Vec3& want) {
  const Vec3 w = glm::normalize(want);
  double worst = 0;
  for (int y = 4; y < im.h - 4; ++y)
    for (int x = 4; x < im.w - 4; ++x)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::fabs(2.0 * im.at(x, y, c) - 1.0 - w[c]));
  return worst;
}

TEST(Bump, HeightRampTiltsTheNormalAsDisplacementWould) {
  TextureScene sc;
  sc.write("bumped.sl", kBumpShader);
  const float a = 1.0f, b = 0.5f;
  write_image(sc.dir() / "ramp.tif", 64, 64, 1, height_ramp(64, 64, a, b));
  sc.write("make.rib", "MakeBump \"ramp.tif\" \"ramp.bump\" \"clamp\" \"clamp\" \"box\" 1 1\n");
  // The unbumped normal's side (z), from the same shader with the bump scaled away.
  const TextureScene::Image flat =
      sc.render("ReadArchive \"make.rib\"\n" + bump_square("ramp.bump", 1, 0.0f));
  ASSERT_EQ(flat.w, 32);
  const float nz = 2.0f * flat.at(16, 16, 2) - 1.0f;
  ASSERT_NEAR(std::fabs(nz), 1.0f, 1e-5);
  const Vec3 want(-a / 2, b / 2, nz);
  for (const char* map : {"ramp.bump", "ramp.tif"})
    for (int named = 0; named < 2; ++named) {
      const double worst = worst_normal(sc.render(bump_square(map, named, 1.0f)), want);
      std::printf("bump ramp, %s, %s form: worst normal error %.2e\n", map,
                  named ? "RISpec" : "short", worst);
      // measured: 4e-6 (the made map), 3e-8 (the plain image)
      EXPECT_LT(worst, 1e-4) << map << (named ? " with N, dPdu, dPdv" : " alone");
    }
  // A map that is not there perturbs nothing (and says so once).
  const TextureScene::Image none = sc.render(bump_square("absent.bump", 1, 1.0f));
  EXPECT_LT(worst_normal(none, Vec3(0, 0, nz)), 1e-6);
  EXPECT_EQ(sc.warnings_with("absent.bump", "not found"), 1);
}

// Bumps far finer than a pixel on a receding plane (waves along its depth, 256 over it):
// filtered over the footprint (as texture() is), the bump's change of the normal is much
// nearer the average of a 64x supersampled reference than point sampling is.
const char* kBumpGrazingShader = R"(
surface bumpx(string name = ""; float width = 1; float rs = 1; float rt = 1) {
  point d = bump(name, s * rs, t * rt, "width", width);
  Oi = 1;
  Ci = 0.5 + 0.5 * zcomp(d);  // the normal leans along the plane's depth (slopes up to 0.42)
}
)";

std::string bump_grazing_scene(int samples, double shading_rate, double width) {
  std::string rib = grazing_scene(samples, shading_rate, width);
  const std::string tex = "Surface \"tex\" \"name\" \"checker.tex\"",
                    filter = " \"filter\" \"box\"";
  rib.replace(rib.find(tex), tex.size(), "Surface \"bumpx\" \"name\" \"waves.bump\"");
  rib.erase(rib.find(filter), filter.size());  // bumps keep OIIO's bicubic: smooth slopes
  return rib;
}

TEST(Bump, MinifiedBumpsAreFilteredNotAliased) {
  TextureScene sc;
  sc.write("bumpx.sl", kBumpGrazingShader);
  std::vector<float> px;
  for (int y = 0; y < 64; ++y)  // four periods down t (into the distance), 16 texels each
    for (int x = 0; x < 64; ++x)
      px.push_back(0.005f * std::sin(2.0f * float(M_PI) * 4.0f * (y + 0.5f) / 64.0f));
  write_image(sc.dir() / "waves.tif", 64, 64, 1, px);
  const std::string make =
      "MakeBump \"waves.tif\" \"waves.bump\" \"periodic\" \"periodic\" \"box\" 1 1\n";
  const TextureScene::Image filtered = sc.render(make + bump_grazing_scene(1, 1.0, 1.0));
  const TextureScene::Image point = sc.render(bump_grazing_scene(1, 1.0, 0.0));
  const TextureScene::Image reference = sc.render(bump_grazing_scene(8, 1.0 / 64.0, 0.0));
  ASSERT_EQ(filtered.w, 64);
  const double e_filtered = rmse(filtered, reference), e_point = rmse(point, reference);
  std::printf(
      "grazing bumps RMSE against the 64x reference: filtered %.4f, point sampled %.4f (%.1fx)\n",
      e_filtered, e_point, e_point / e_filtered);
  // measured: 0.0366 against 0.0713 (1.9x). The point-sampled error is aliasing, so it moves
  // with where the shading points fall: 0.107 (2.9x) before watertight dicing put each
  // piece's side vertices on its edge's lattice; the filtered error did not move (0.0364).
  EXPECT_LT(e_filtered, 0.045);
  EXPECT_LT(e_filtered * 1.6, e_point);
  EXPECT_EQ(sc.warnings_with("waves"), 0);
}

// ---- environment(): maps whose regions have known colours, looked up along known directions
// by one polygon per pixel (a Format N 1 strip), each with its own direction.

// RenderMan's cube faces, px nx py ny pz nz: each is what a RenderMan (left-handed) camera at
// the origin sees looking along the face's axis with the given up; the image's right is then
// up x forward. This is the table the test holds the maker to, written from that rule alone.
struct Face {
  Vec3 forward, up;
  Vec3 right() const { return glm::cross(up, forward); }
};
const Face kFaces[6] = {{{1, 0, 0}, {0, 1, 0}},  {{-1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, -1}},
                        {{0, -1, 0}, {0, 0, 1}}, {{0, 0, 1}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}}};
const char* kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

// Writes the six faces (16x16, 3 channels) with `texel(face, x, y)` and makes them into
// "env.tex" with a 90 degree field of view.
std::string cube_map(TextureScene& sc, const std::function<Vec3(int, int, int)>& texel) {
  std::string make = "MakeCubeFaceEnvironment";
  for (int f = 0; f < 6; ++f) {
    std::vector<float> px;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const Vec3 c = texel(f, x, y);
        px.insert(px.end(), {c.x, c.y, c.z});
      }
    write_image(sc.dir() / (std::string(kFaceNames[f]) + ".tif"), 16, 16, 3, px);
    make += std::string(" \"") + kFaceNames[f] + ".tif\"";
  }
  return make + " \"env.tex\" 90 \"box\" 1 1\n";
}

// `dirs.size()` pixels in a row, pixel k shaded by `shader` with "dir" dirs[k] (given in world
// space). The camera is turned (camera x = world z, camera z = -world x) so that world and
// current space differ.
std::string direction_strip(const std::string& make, const std::string& shader,
                            const std::vector<Vec3>& dirs) {
  std::string rib = make + "Format " + std::to_string(dirs.size()) +
                    " 1 1\nProjection \"orthographic\"\n" + "ScreenWindow 0 " +
                    std::to_string(dirs.size()) +
                    " 0 1\nPixelSamples 1 1\nPixelFilter \"box\" 1 1\n"
                    "Transform [0 0 -1 0  0 1 0 0  1 0 0 0  0 0 1 1]\nWorldBegin\n";
  for (size_t k = 0; k < dirs.size(); ++k) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "Surface \"%s\" \"name\" \"env.tex\" \"dir\" [%g %g %g]\n"
                  "Polygon \"P\" [0 0 %zu  0 0 %zu  0 1 %zu  0 1 %zu]\n",
                  shader.c_str(), dirs[k].x, dirs[k].y, dirs[k].z, k, k + 1, k + 1, k);
    rib += buf;
  }
  return rib + "WorldEnd\n";
}

// "world": the map is indexed by world directions, as shinymetal does; "current": by the
// vector as the shader holds it (RISpec: environment() transforms nothing).
const char* kEnvShaders[2][2] = {
    {"envworld.sl",
     "surface envworld(string name = \"\"; vector dir = 0) {\n"
     "  Oi = 1; Ci = color environment(name, vtransform(\"world\", dir)); }\n"},
    {"envcurrent.sl",
     "surface envcurrent(string name = \"\"; vector dir = 0) {\n"
     "  Oi = 1; Ci = color environment(name, dir); }\n"}};

void write_env_shaders(TextureScene& sc) {
  for (const auto& s : kEnvShaders) sc.write(s[0], s[1]);
}

const Vec3 kFaceColours[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};

TEST(Environment, CubeFacesGiveTheirColoursAlongTheWorldAxes) {
  TextureScene sc;
  write_env_shaders(sc);
  const std::string make = cube_map(sc, [](int f, int, int) { return kFaceColours[f]; });
  std::vector<Vec3> axes;
  for (const Face& f : kFaces) axes.push_back(f.forward);
  const TextureScene::Image world = sc.render(direction_strip(make, "envworld", axes));
  ASSERT_EQ(world.w, 6);
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(world.at(f, 0, c), kFaceColours[f][c], 2e-3) << kFaceNames[f] << " channel " << c;
  // Untransformed, the lookup takes the camera-space vector as it is: world +x is camera -z
  // (the nz face), world +z is camera +x (px), world y is camera y.
  const int seen[6] = {5, 4, 2, 3, 0, 1};
  const TextureScene::Image current = sc.render(direction_strip(make, "envcurrent", axes));
  ASSERT_EQ(current.w, 6);
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(current.at(f, 0, c), kFaceColours[seen[f]][c], 2e-3)
          << kFaceNames[f] << " channel " << c;
  EXPECT_TRUE(sc.warnings().empty()) << sc.warnings()[0];
}

// Each face says which face it is (channel 0), and which half across (1: right) and down
// (2: bottom) a texel lies in; directions half way from a face's centre towards its corners
// must find the face and the quadrant the RenderMan camera saw there.
TEST(Environment, CubeFacesKeepRenderMansOrientation) {
  TextureScene sc;
  write_env_shaders(sc);
  const std::string make = cube_map(sc, [](int f, int x, int y) {
    return Vec3((f + 1) / 8.0f, x >= 8 ? 1.0f : 0.0f, y >= 8 ? 1.0f : 0.0f);
  });
  std::vector<Vec3> dirs;
  for (const Face& f : kFaces)
    for (int q = 0; q < 4; ++q)  // right and down half way to the face's edge: +-0.5 on it
      dirs.push_back(f.forward + (q & 1 ? 0.5f : -0.5f) * f.right() -
                     (q & 2 ? 0.5f : -0.5f) * f.up);
  const TextureScene::Image im = sc.render(direction_strip(make, "envworld", dirs));
  ASSERT_EQ(im.w, 24);
  for (int f = 0; f < 6; ++f)
    for (int q = 0; q < 4; ++q) {
      const int k = f * 4 + q;
      EXPECT_NEAR(im.at(k, 0, 0), (f + 1) / 8.0f, 2e-3) << kFaceNames[f] << " quadrant " << q;
      EXPECT_NEAR(im.at(k, 0, 1), q & 1 ? 1.0f : 0.0f, 2e-3)
          << kFaceNames[f] << " quadrant " << q << " across";
      EXPECT_NEAR(im.at(k, 0, 2), q & 2 ? 1.0f : 0.0f, 2e-3)
          << kFaceNames[f] << " quadrant " << q << " down";
    }
}

// A lat-long map in RenderMan's orientation: +z along the top edge, -z along the bottom, and
// s = 1/2 + atan2(y, x) / 2pi along the equator (+x in the middle, +y at 3/4, -y at 1/4, -x
// at the seam), as Aqsis and OpenImageIO's z-up convention have it.
TEST(Environment, LatLongMapGivesItsRegionsAlongTheWorldAxes) {
  TextureScene sc;
  write_env_shaders(sc);
  const int W = 32, H = 16;
  std::vector<float> px;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float s = (x + 0.5f) / W, t = (y + 0.5f) / H;
      const int region = t < 0.25f                  ? 4
                         : t > 0.75f                ? 5
                         : s < 0.125f || s > 0.875f ? 1
                         : s < 0.375f               ? 3
                         : s < 0.625f               ? 0
                                                    : 2;
      px.insert(px.end(), {kFaceColours[region].x, kFaceColours[region].y, kFaceColours[region].z});
    }
  write_image(sc.dir() / "latlong.tif", W, H, 3, px);
  std::vector<Vec3> axes;
  for (const Face& f : kFaces) axes.push_back(f.forward);
  const TextureScene::Image im = sc.render(direction_strip(
      "MakeLatLongEnvironment \"latlong.tif\" \"env.tex\" \"box\" 1 1\n", "envworld", axes));
  ASSERT_EQ(im.w, 6);
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(im.at(f, 0, c), kFaceColours[f][c], 2e-3) << kFaceNames[f] << " channel " << c;
  EXPECT_TRUE(sc.warnings().empty()) << sc.warnings()[0];
}

// ---- shadow(): a hand-made depth map seen from a light straight above (orthographic, 4x4
// world units), and a camera straight above the ground plane y = 0 (128 pixels over 4 units).
using M16 = std::array<float, 16>;
const M16 kLightCamera = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 10, 1};  // camera z = 10 - y
const M16 kLightScreen = {0.5f, 0, 0, 0, 0, 0, -1, 0, 0, 0.5f, 0, 0, 0, 0, 10, 1};  // x/2, z/2

const char* kShadowShader = R"(
surface shadowed(string name = ""; float blur = 0; float bias = 0; float samples = 16) {
  Oi = 1;
  Ci = 1 - shadow(name, P, "blur", blur, "bias", bias, "samples", samples);
}
)";

// A depth map of `res`^2 texels whose depth at world (x, z) is `depth(x, z)`.
void write_depth_map(TextureScene& sc, int res, const std::function<float(double, double)>& depth) {
  std::vector<float> px(size_t(res) * res);
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      const double x = 4.0 * (i + 0.5) / res - 2.0, z = 2.0 - 4.0 * (j + 0.5) / res;
      px[size_t(j) * res + i] = depth(x, z);
    }
  write_image(sc.dir() / "depth.tif", res, res, 1, px,
              {{"worldtocamera", kLightCamera}, {"worldtoscreen", kLightScreen}});
}

// The ground seen from straight above (128 pixels over 4 units), shaded by `map`.
std::string beauty_frame(const std::string& receiver, double blur, double bias,
                         const std::string& map) {
  return "Format 128 128 1\nProjection \"orthographic\"\n"
         "ScreenWindow -2 2 -2 2\nPixelSamples 2 2\nPixelFilter \"box\" 1 1\n"
         "Transform [1 0 0 0  0 0 -1 0  0 1 0 0  0 0 5 1]\nWorldBegin\n"
         "Surface \"shadowed\" \"name\" \"" +
         map + "\" \"blur\" " + std::to_string(blur) + " \"bias\" " + std::to_string(bias) + "\n" +
         receiver + "WorldEnd\n";
}

std::string shadow_scene(const std::string& receiver, double blur, double bias) {
  return "MakeShadow \"depth.tif\" \"depth.shad\"\n" +
         beauty_frame(receiver, blur, bias, "depth.shad");
}
double mean_shadow(const TextureScene::Image& im) {
  double sum = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) sum += 1.0 - im.at(x, y, 0);
  return sum / (double(im.w) * im.h);
}

const char* kGround = "Polygon \"P\" [-2 0 -2  2 0 -2  2 0 2  -2 0 2]\n";

TEST(Shadow, SquareOccluderShadowsItsAreaAndBlurWidensTheEdge) {
  TextureScene sc;
  sc.write("shadowed.sl", kShadowShader);
  write_depth_map(sc, 256, [](double x, double z) {
    return std::fabs(x) < 0.5 && std::fabs(z) < 0.5 ? 9.0f : 10.0f;
  });
  double area[2];
  int edge[2];
  for (int b = 0; b < 2; ++b) {
    TextureScene::Image im = sc.render(shadow_scene(kGround, b ? 0.03 : 0.0, 0.01));
    ASSERT_EQ(im.w, 128);
    double sum = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) sum += 1.0 - im.at(x, y, 0);
    area[b] = sum * (4.0 / 128) * (4.0 / 128);
    edge[b] = 0;
    for (int x = 0; x < 128; ++x) edge[b] += im.at(x, 64, 0) > 0.02f && im.at(x, 64, 0) < 0.98f;
  }
  std::printf("shadowed area %.4f (blur 0), %.4f (blur 0.03); edge pixels in a row %d, %d\n",
              area[0], area[1], edge[0], edge[1]);
  EXPECT_NEAR(area[0], 1.0, 0.01);
  EXPECT_NEAR(area[1], 1.0, 0.02);
  EXPECT_GE(edge[1], edge[0] + 4);
  EXPECT_TRUE(sc.warnings().empty()) << sc.warnings()[0];
}

TEST(Shadow, BiasRemovesSelfShadowingAcne) {
  TextureScene sc;
  sc.write("shadowed.sl", kShadowShader);
  // The receiver is itself in the map: a tilted plane y = 0.3 x, so depths vary within a texel.
  write_depth_map(sc, 128, [](double x, double) { return static_cast<float>(10.0 - 0.3 * x); });
  const char* tilted = "Polygon \"P\" [-2 -0.6 -2  2 0.6 -2  2 0.6 2  -2 -0.6 2]\n";
  double mean[2];
  for (int b = 0; b < 2; ++b) {
    TextureScene::Image im = sc.render(shadow_scene(tilted, 0.0, b ? 0.05 : 0.0));
    ASSERT_EQ(im.w, 128);
    double sum = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) sum += 1.0 - im.at(x, y, 0);
    mean[b] = sum / (128.0 * 128.0);
  }
  std::printf("self-shadowed fraction: %.4f with no bias, %.5f with bias 0.05\n", mean[0], mean[1]);
  EXPECT_GT(mean[0], 0.2);
  EXPECT_LT(mean[1], 1e-3);
  // A shader that gives no bias gets the scene's: Option "shadow" "bias".
  sc.write("unbiased.sl",
           "surface unbiased(string name = \"\") { Oi = 1; Ci = 1 - shadow(name, P); }\n");
  std::string rib = shadow_scene(tilted, 0.0, 0.0);
  rib.replace(rib.find("Surface \"shadowed\""), 18, "Surface \"unbiased\"");
  const double plain = mean_shadow(sc.render(rib));
  const double biased = mean_shadow(sc.render("Option \"shadow\" \"bias\" [0.05]\n" + rib));
  std::printf("self-shadowed fraction, bias from the option: %.4f without, %.5f with\n", plain,
              biased);
  EXPECT_GT(plain, 0.2);
  EXPECT_LT(biased, 1e-3);
}

// A two-pass scene: the light's view rendered as a depth image (Display "zfile"), made into a
// shadow map (MakeShadow of that Display), read by the beauty frame; or (direct) rendered
// as the map itself (Display "shadow"). The map's matrices come
// from the pass's camera, so the shadow lands where the occluder's is; with "midpoint" the
// ground does not shadow itself even without a bias.
const char* kOccluder = "Polygon \"P\" [-0.5 1 -0.5  0.5 1 -0.5  0.5 1 0.5  -0.5 1 0.5]\n";

// `direct`: the pass is a Display "shadow" (the map itself), with no MakeShadow.
std::string two_pass_scene(const std::string& depthfilter, double bias,
                           const std::string& occluders, const std::string& receiver,
                           bool direct = false) {
  return "FrameBegin 1\nFormat 256 256 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
         "PixelSamples 2 2\nHider \"hidden\" \"depthfilter\" \"" +
         depthfilter + "\"\n" +
         (direct ? "Display \"pass.shad\" \"shadow\" \"z\"\n"
                 : "Display \"pass.z\" \"zfile\" \"z\"\n") +
         "Transform [1 0 0 0  0 0 -1 0  0 1 0 0  0 0 10 1]\n"
         "WorldBegin\n" +
         occluders + receiver + "WorldEnd\nFrameEnd\n" +
         (direct ? "" : "MakeShadow \"pass.z\" \"pass.shad\"\n") + "FrameBegin 2\n" +
         beauty_frame(receiver, 0.0, bias, "pass.shad") + "FrameEnd\n";
}

TEST(Shadow, DepthPassMadeIntoAShadowMapShadowsTheOccludersArea) {
  for (const char* filter : {"min", "midpoint", "direct"}) {
    TextureScene sc;
    sc.write("shadowed.sl", kShadowShader);
    const bool mid = std::string(filter) != "min", direct = std::string(filter) == "direct";
    TextureScene::Image im = sc.render_passes(
        two_pass_scene(direct ? "midpoint" : filter, mid ? 0.0 : 0.01, kOccluder, kGround, direct));
    ASSERT_EQ(im.w, 128) << filter;
    const double area = mean_shadow(im) * 16.0;
    std::printf("depth pass %s: shadowed area %.4f (the occluder's: 1)\n", filter, area);
    EXPECT_NEAR(area, 1.0, 0.01) << filter;
    EXPECT_TRUE(sc.warnings().empty()) << sc.warnings()[0];
  }
}

// A tilted receiver in its own depth pass: with the nearest depth and no bias it shadows
// itself over much of its area (acne); with the midpoint depth it does not at all.
TEST(Shadow, MidpointDepthNeedsNoBias) {
  const char* tilted = "Polygon \"P\" [-2 -0.6 -2  2 0.6 -2  2 0.6 2  -2 -0.6 2]\n";
  double acne[2];
  for (int mid = 0; mid < 2; ++mid) {
    TextureScene sc;
    sc.write("shadowed.sl", kShadowShader);
    TextureScene::Image im =
        sc.render_passes(two_pass_scene(mid ? "midpoint" : "min", 0.0, "", tilted));
    ASSERT_EQ(im.w, 128);
    acne[mid] = mean_shadow(im);
  }
  std::printf("self-shadowed fraction, no bias: %.4f (min depth), %.5f (midpoint)\n", acne[0],
              acne[1]);
  EXPECT_GT(acne[0], 0.1);
  EXPECT_LT(acne[1], 1e-4);
}

TEST(Shadow, MissingMapIsUnoccluded) {
  TextureScene sc;
  sc.write("shadowed.sl", kShadowShader);
  TextureScene::Image im = sc.render(
      "Format 8 8 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
      "Transform [1 0 0 0  0 0 -1 0  0 1 0 0  0 0 5 1]\nWorldBegin\nSurface \"shadowed\" \"name\" "
      "\"none.shad\"\n" +
      std::string(kGround) + "WorldEnd\n");
  ASSERT_EQ(im.w, 8);
  EXPECT_FLOAT_EQ(im.at(4, 4, 0), 1.0f);
  EXPECT_EQ(sc.warnings_with("none.shad", "not found"), 1);
}

}  // namespace
}  // namespace reyes
