// Every input kept in tests/fuzz/regressions/ (crashes and hangs found by fuzzing or by
// hand) goes through the same path as the fuzz target, in the normal test suite too: it
// must end as a scene or an error whose messages name file:line, never a crash or a hang
// (ctest's TIMEOUT bounds it).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/reyes/frame_setup.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> inputs() {
  std::vector<std::string> out;
  const fs::path dir = fs::path(REYES_TEST_SCENES_DIR) / ".." / "tests" / "fuzz" / "regressions";
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, EndsAsASceneOrAnError) {
  std::ifstream f(GetParam(), std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_text(s.str(), "fuzz.rib", "/nonexistent-fuzz-root", diag);
  // As the fuzz target demands: every message names the file and line it comes from.
  const std::regex located("\\.rib:[0-9]");
  for (const auto& e : r.errors) EXPECT_TRUE(std::regex_search(e, located)) << e;
  for (const auto& w : diag.warnings()) EXPECT_TRUE(std::regex_search(w, located)) << w;
  if (!r.ok()) return;
  for (const auto& frame : r.frames) FrameSetup setup(*frame);
}

INSTANTIATE_TEST_SUITE_P(Kept, FuzzRegression, ::testing::ValuesIn(inputs()), [](const auto& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

}  // namespace
}  // namespace reyes
