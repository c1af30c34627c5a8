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
#include "common/shading/vm.h"
#include "common/sl/compile.h"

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

// As tests/fuzz/sl_fuzzer.cpp: compile without preprocessing; a program runs once over a
// 4 x 3 grid with small loop limits. It must simply return (compile errors and a
// ShaderError are clean ends).
void compile_and_run_once(const std::string& text) {
  const sl::CompileResult r = sl::compile_text(text, "fuzz.sl");
  if (!r.program) return;
  constexpr int nu = 3, nv = 2, n = (nu + 1) * (nv + 1);
  ShadingEnv env;
  env.n = n;
  env.nu = nu;
  env.nv = nv;
  env.loop_limit = 1000;
  env.print = [](const std::string&) {};
  env.warn_once = [](const std::string&) {};
  try {
    ShaderRun run(r.program, env);
    std::vector<float> u(n), v(n), P(3 * n), N(3 * n, 0.0f);
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        const int k = j * (nu + 1) + i;
        u[k] = static_cast<float>(i) / nu;
        v[k] = static_cast<float>(j) / nv;
        P[k] = u[k], P[n + k] = v[k], P[2 * n + k] = 1.0f;
        N[2 * n + k] = -1.0f;
      }
    auto set = [&](const char* name, const std::vector<float>& soa) {
      if (int g = run.global(name); g >= 0) run.set_varying(g, soa.data());
    };
    set("u", u), set("v", v), set("s", u), set("t", v), set("P", P), set("I", P);
    set("N", N), set("Ng", N);
    const float du = 1.0f / nu, dv = 1.0f / nv;
    if (int g = run.global("du"); g >= 0) run.set_uniform(g, &du);
    if (int g = run.global("dv"); g >= 0) run.set_uniform(g, &dv);
    run.run();
  } catch (const ShaderError&) {
  }
}

class SlFuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(SlFuzzRegression, CompilesAndRunsOrFailsCleanly) {
  std::ifstream f(GetParam(), std::ios::binary);
  ASSERT_TRUE(f) << GetParam();
  std::stringstream s;
  s << f.rdbuf();
  compile_and_run_once(s.str());  // a crash, a hang (ctest's TIMEOUT) or a throw fails it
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
