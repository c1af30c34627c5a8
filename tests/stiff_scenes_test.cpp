// Stiff and extreme scenes (scenes/stiff/*.rib). Each scene states its expected outcome in
// "##" comment lines at its top, and this test holds it to them:
//
//   ## expect: render                 parses and renders (the default)
//   ## expect: error "text"           loading fails; the first error names file:line and text
//                                     (repeatable: every text must be in it)
//   ## expect: render-error "text"    loads, but rendering stops with an error holding text
//   ## warns: "text"                  some warning holds text (repeatable)
//   ## quiet                          no warning at all
//   ## check: empty                   every pixel has alpha 0
//   ## check: full                    every pixel has alpha 1
//   ## check: mean-alpha V TOL        the mean alpha of the image is V within TOL
//   ## check: mean-rgb R G B TOL      the mean colour likewise
//   ## check: max-alpha V TOL         the largest alpha is V within TOL
//   ## check: same-as FILE TOL        RMSE against FILE (in scenes/stiff/ref/) is below TOL
//   ## check: max-splits N            the frame's splits, all buckets, are at most N
//   ## check: max-dicing V            micropolygons diced per covered pixel per ShadingRate
//                                     (--stats's "dicing", 1 ideal) is at most V
//
// Every rendered scene must also give only finite pixels, and a process that renders one
// must stay below a memory bound (ctest runs each scene in its own process; its time is
// bounded by the ctest TIMEOUT).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "common/reyes/frame_renderer.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

namespace fs = std::filesystem;

fs::path stiff_dir() { return fs::path(REYES_TEST_SCENES_DIR) / "stiff"; }

struct Check {
  std::string kind;
  std::vector<double> nums;
  std::string file;
};

struct Expectation {
  std::string outcome = "render";        // render | error | render-error
  std::vector<std::string> error_texts;  // each must be in the error
  std::vector<std::string> warnings;
  bool quiet = false;
  std::vector<Check> checks;
};

// The text between the first and the last double quote of the rest of the line, with \"
// standing for a quote inside it.
std::string quoted(std::istream& in) {
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t a = rest.find('"'), b = rest.rfind('"');
  if (a == std::string::npos || b <= a) return {};
  std::string s = rest.substr(a + 1, b - a - 1), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '"') continue;
    out += s[i];
  }
  return out;
}

Expectation read_expectation(const fs::path& path) {
  Expectation e;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("##", 0) != 0) continue;
    std::istringstream in(line.substr(2));
    std::string key;
    in >> key;
    if (key == "expect:") {
      in >> e.outcome;
      if (e.outcome != "render") e.error_texts.push_back(quoted(in));
    } else if (key == "warns:") {
      e.warnings.push_back(quoted(in));
    } else if (key == "quiet") {
      e.quiet = true;
    } else if (key == "check:") {
      Check c;
      in >> c.kind;
      if (c.kind == "same-as") in >> c.file;
      double v;
      while (in >> v) c.nums.push_back(v);
      e.checks.push_back(c);
    } else {
      ADD_FAILURE() << path << ": unknown directive " << key;
    }
  }
  return e;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(stiff_dir()))
    if (entry.path().extension() == ".rib") out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

FrameImage render_file(const fs::path& path, Diagnostics& diag) {
  BuildResult r = load_rib_file(path, diag);
  if (!r.ok() || r.frames.empty()) {
    ADD_FAILURE() << path << ": " << (r.errors.empty() ? "no frame" : r.errors[0]);
    return {};
  }
  RenderSettings settings;
  settings.threads = 2;
  FrameResult fr = render_frame(*r.frames[0], settings);
  for (const std::string& w : stats_warnings(*r.frames[0], fr.stats)) diag.warn(w);
  return fr.image;
}

double mean_channel(const FrameImage& im, int c) {
  const auto& px = im.rgba();
  double sum = 0;
  for (size_t i = c; i < px.size(); i += 4) sum += px[i];
  return sum / (px.size() / 4);
}

void run_check(const Check& c, const FrameImage& im) {
  const auto& px = im.rgba();
  auto num = [&](size_t i) {
    if (i >= c.nums.size()) {
      ADD_FAILURE() << "check " << c.kind << " needs " << i + 1 << " numbers";
      return 0.0;
    }
    return c.nums[i];
  };
  if (c.kind == "empty" || c.kind == "full") {
    const float want = c.kind == "empty" ? 0.0f : 1.0f;
    size_t bad = 0;
    for (size_t i = 3; i < px.size(); i += 4) bad += px[i] != want;
    EXPECT_EQ(bad, 0u) << bad << " pixels have alpha other than " << want;
  } else if (c.kind == "mean-alpha") {
    EXPECT_NEAR(mean_channel(im, 3), num(0), num(1));
  } else if (c.kind == "mean-rgb") {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean_channel(im, k), num(k), num(3)) << "channel " << k;
  } else if (c.kind == "max-alpha") {
    float m = 0;
    for (size_t i = 3; i < px.size(); i += 4) m = std::max(m, px[i]);
    EXPECT_NEAR(m, num(0), num(1));
  } else if (c.kind == "same-as") {
    Diagnostics diag;
    diag.set_quiet(true);
    FrameImage ref = render_file(stiff_dir() / "ref" / c.file, diag);
    ASSERT_EQ(ref.rgba().size(), px.size()) << "reference " << c.file << " has another size";
    double se = 0;
    for (size_t i = 0; i < px.size(); ++i) se += (px[i] - ref.rgba()[i]) * (px[i] - ref.rgba()[i]);
    EXPECT_LT(std::sqrt(se / px.size()), num(0)) << "RMSE against " << c.file;
  } else {
    ADD_FAILURE() << "unknown check " << c.kind;
  }
}

long peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;  // Linux reports KiB
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr long kMemoryBoundMiB = 6144;
#else
constexpr long kMemoryBoundMiB = 2048;
#endif

class StiffScene : public ::testing::TestWithParam<std::string> {};

TEST_P(StiffScene, MeetsItsExpectation) {
  const fs::path path = stiff_dir() / GetParam();
  const Expectation e = read_expectation(path);
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_file(path, diag);
  if (e.outcome == "error") {
    ASSERT_FALSE(r.ok()) << "expected an error holding: " << e.error_texts[0];
    EXPECT_TRUE(std::regex_search(r.errors[0], std::regex("\\.rib:[0-9]+: ")))
        << "the error does not name the file and line: " << r.errors[0];
    for (const auto& text : e.error_texts)
      EXPECT_NE(r.errors[0].find(text), std::string::npos) << r.errors[0];
    return;
  }
  ASSERT_TRUE(r.ok()) << r.errors[0];
  ASSERT_FALSE(r.frames.empty());
  RenderSettings settings;
  settings.threads = 2;
  FrameResult fr;
  if (e.outcome == "render-error") {
    try {
      fr = render_frame(*r.frames[0], settings);
      ADD_FAILURE() << "rendered, but expected an error holding: " << e.error_texts[0];
    } catch (const std::exception& ex) {
      for (const auto& text : e.error_texts)
        EXPECT_NE(std::string(ex.what()).find(text), std::string::npos) << ex.what();
    }
    return;
  }
  ASSERT_EQ(e.outcome, "render") << "unknown outcome";
  fr = render_frame(*r.frames[0], settings);
  for (const std::string& w : stats_warnings(*r.frames[0], fr.stats)) diag.warn(w);
  for (float v : fr.image.rgba()) ASSERT_TRUE(std::isfinite(v)) << "non-finite pixel";
  const std::vector<std::string> warnings = diag.warnings();
  for (const std::string& want : e.warnings) {
    bool found = false;
    for (const auto& w : warnings) found = found || w.find(want) != std::string::npos;
    EXPECT_TRUE(found) << "no warning holds \"" << want << "\"";
  }
  if (e.quiet)
    for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const auto& w : warnings)
    EXPECT_NE(w.find(".rib:"), std::string::npos) << "warning without a location: " << w;
  for (const Check& c : e.checks) {
    SCOPED_TRACE("check " + c.kind);
    if (c.kind == "max-splits")  // work, counted: the frame's splits (all buckets)
      EXPECT_LE(fr.stats.splits, c.nums.empty() ? 0.0 : c.nums[0]);
    else if (c.kind == "max-dicing")
      EXPECT_LE(double(fr.stats.diced_area) / std::max<uint64_t>(1, fr.stats.covered_area),
                c.nums.empty() ? 0.0 : c.nums[0]);
    else
      run_check(c, fr.image);
  }
  std::printf("%s: %.3f s, %llu splits, %llu micropolygons, dicing %.2f, peak RSS %ld MiB\n",
              GetParam().c_str(), fr.seconds, (unsigned long long)fr.stats.splits,
              (unsigned long long)fr.stats.micropolygons_diced,
              double(fr.stats.diced_area) / std::max<uint64_t>(1, fr.stats.covered_area),
              peak_rss_mib());
  EXPECT_LT(peak_rss_mib(), kMemoryBoundMiB);
}

INSTANTIATE_TEST_SUITE_P(Stiff, StiffScene, ::testing::ValuesIn(scene_names()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 4);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(StiffScenes, AtLeastTwentyWithAnExpectation) {
  const auto names = scene_names();
  EXPECT_GE(names.size(), 20u);
  for (const auto& n : names) {
    std::ifstream f(stiff_dir() / n);
    std::string first;
    std::getline(f, first);
    EXPECT_EQ(first.rfind("##", 0), 0u) << n << " does not start with its expectation";
  }
}

}  // namespace
}  // namespace reyes
