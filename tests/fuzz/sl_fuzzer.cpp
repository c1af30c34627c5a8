// libFuzzer entry point for the shading-language compiler front end: any bytes as shader
// source (no preprocessing: libmcpp keeps global state), through lex, parse, check, lower
// and uniformity inference; when a program results it runs once in the VM on a tiny grid.
// A crash, a sanitizer report, a leak, a hang or an allocation over libFuzzer's
// -rss_limit_mb is a bug: bad source must end as compile errors, a program, or a
// ShaderError at run time (a loop past its limit). The same path replays the kept inputs
// of tests/fuzz/regressions-sl/ in tests/fuzz_regressions_test.cpp.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/shading/vm.h"
#include "common/sl/compile.h"

namespace {

// One run over a (nu+1) x (nv+1) grid on the unit square, globals set as tests/sl's SlRun
// sets them. Loops end after a few iterations so runaway loops fail fast.
void run_once(const std::shared_ptr<const reyes::sl::Program>& program) {
  constexpr int nu = 3, nv = 2, n = (nu + 1) * (nv + 1);
  reyes::ShadingEnv env;
  env.n = n;
  env.nu = nu;
  env.nv = nv;
  env.loop_limit = 1000;
  env.print = [](const std::string&) {};
  env.warn_once = [](const std::string&) {};
  try {
    reyes::ShaderRun run(program, env);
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
      if (int r = run.global(name); r >= 0) run.set_varying(r, soa.data());
    };
    set("u", u), set("v", v), set("s", u), set("t", v), set("P", P), set("I", P);
    set("N", N), set("Ng", N);
    const float du = 1.0f / nu, dv = 1.0f / nv;
    if (int r = run.global("du"); r >= 0) run.set_uniform(r, &du);
    if (int r = run.global("dv"); r >= 0) run.set_uniform(r, &dv);
    run.run();
  } catch (const reyes::ShaderError&) {
    // A run-time shader error (a loop past its limit) is a clean end.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 16)) return -1;  // shaders are small; keep the corpus so
  const std::string text(reinterpret_cast<const char*>(data), size);
  const reyes::sl::CompileResult r = reyes::sl::compile_text(text, "fuzz.sl");
  if (r.program) run_once(r.program);
  return 0;
}
