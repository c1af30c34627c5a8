#pragma once
// The shading-language fuzz path, shared by the fuzz target (sl_fuzzer.cpp) and the replay
// of its kept inputs (tests/fuzz_regressions_test.cpp): compile without preprocessing
// (libmcpp keeps global state); a program runs once over a 4 x 3 grid on the unit square
// with a small loop budget. It must simply return: compile errors and a ShaderError are
// clean ends.
#include <string>
#include <vector>

#include "common/shading/vm.h"
#include "common/sl/compile.h"

namespace reyes::fuzz {

inline void compile_and_run_once(const std::string& text) {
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

}  // namespace reyes::fuzz
