// Every input kept in tests/fuzz/regressions/ (crashes and hangs found by fuzzing or by
// hand) goes through the same path as the fuzz target, in the normal test suite too: it
// must end as a scene or an error whose messages name file:line, never a crash or a hang
// (ctest's TIMEOUT bounds it). Likewise every shading-language input kept in
// tests/fuzz/regressions-sl/ goes through tests/fuzz/sl_fuzzer.cpp's path: compile_text,
// then one VM run on a tiny grid when a program results.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/reyes/frame_setup.h"
#include "common/rib/scene_loader.h"
#include "tests/fuzz/sl_run_once.h"

namespace reyes {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> inputs(const char* folder = "regressions") {
  std::vector<std::string> out;
  const fs::path dir = fs::path(REYES_TEST_SCENES_DIR) / ".." / "tests" / "fuzz" / folder;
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

class SlFuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(SlFuzzRegression, CompilesAndRunsOrFailsCleanly) {
  std::ifstream f(GetParam(), std::ios::binary);
  ASSERT_TRUE(f) << GetParam();
  std::stringstream s;
  s << f.rdbuf();
  fuzz::compile_and_run_once(s.str());  // a crash, a hang (ctest's TIMEOUT) or a throw fails it
}

INSTANTIATE_TEST_SUITE_P(KeptSl, SlFuzzRegression, ::testing::ValuesIn(inputs("regressions-sl")),
                         [](const auto& info) {
                           std::string n = fs::path(info.param).filename().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace reyes
