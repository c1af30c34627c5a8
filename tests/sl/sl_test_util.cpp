#include "tests/sl/sl_test_util.h"

#include <gtest/gtest.h>

namespace reyes::test {

sl::CompileResult compile_source(const std::string& src, const std::string& name) {
  return sl::compile_text(src, name);
}

SlRun::SlRun(const std::string& src, SlGrid grid) : grid_(grid) {
  sl::CompileResult r = compile_source(src);
  if (!r.program) {
    ADD_FAILURE() << "compile failed: " << r.first_error();
    return;
  }
  program_ = r.program;
  env_.n = grid.n();
  env_.nu = grid.nu;
  env_.nv = grid.nv;
  run_ = std::make_unique<ShaderRun>(program_, env_);
  const int n = grid.n();
  std::vector<float> u(n), v(n), P(3 * n);
  for (int j = 0; j <= grid.nv; ++j)
    for (int i = 0; i <= grid.nu; ++i) {
      int k = j * (grid.nu + 1) + i;
      u[k] = static_cast<float>(i) / grid.nu;
      v[k] = grid.nv ? static_cast<float>(j) / grid.nv : 0.0f;
      P[k] = u[k], P[n + k] = v[k], P[2 * n + k] = 1.0f;
    }
  set_global("u", u);
  set_global("v", v);
  set_global("s", u);
  set_global("t", v);
  set_global("P", P);
  const float du = 1.0f / grid.nu, dv = grid.nv ? 1.0f / grid.nv : 0.0f;
  if (int r = run_->global("du"); r >= 0) run_->set_uniform(r, &du);
  if (int r = run_->global("dv"); r >= 0) run_->set_uniform(r, &dv);
  std::vector<float> N(3 * n, 0.0f);
  for (int k = 0; k < n; ++k) N[2 * n + k] = -1.0f;
  set_global("N", N);
  set_global("Ng", N);
  set_global("I", P);
}

void SlRun::set_global(const std::string& name, const std::vector<float>& soa) {
  if (!run_) return;
  const int r = run_->global(name);
  if (r >= 0) run_->set_varying(r, soa.data());
}

void SlRun::execute() {
  if (run_) run_->run();
}

int SlRun::reg_of(const std::string& name) const {
  if (int g = run_->global(name); g >= 0) return g;
  if (int p = run_->find_param(name); p >= 0) return program_->params[p].reg;
  for (size_t r = 0; r < program_->regs.size(); ++r)
    if (program_->regs[r].name == name) return static_cast<int>(r);
  return -1;
}

float SlRun::get(const std::string& name, int k, int c) const {
  if (!run_) return NAN;
  const int r = reg_of(name);
  if (r < 0) {
    ADD_FAILURE() << "no variable " << name;
    return NAN;
  }
  return run_->reg(r, c)[run_->varying(r) ? k : 0];
}

}  // namespace reyes::test
