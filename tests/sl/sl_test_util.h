#pragma once
// Runs shading-language source over a small synthetic grid, for the VM and compiler tests.
#include <memory>
#include <string>
#include <vector>

#include "common/shading/vm.h"
#include "common/sl/compile.h"

namespace reyes::test {

struct SlGrid {
  int nu = 3, nv = 2;  // (nu+1) x (nv+1) points
  int n() const { return (nu + 1) * (nv + 1); }
};

class SlRun {
 public:
  // Compiles `src`; fails the calling test (ADD_FAILURE) with the first error if any.
  SlRun(const std::string& src, SlGrid grid = {});
  bool ok() const { return program_ != nullptr; }
  ShaderRun& run() { return *run_; }
  ShadingEnv& env() { return env_; }
  // Sets a global from a function of (i, j) grid indices; sets u, v, s, t, du, dv, P on
  // a unit square by default.
  void set_global(const std::string& name, const std::vector<float>& soa);
  void execute();
  // Component c of point k of a global or a parameter (by name).
  float get(const std::string& name, int k, int c = 0) const;
  const sl::Program& program() const { return *program_; }
  const SlGrid& grid() const { return grid_; }

 private:
  int reg_of(const std::string& name) const;
  SlGrid grid_;
  std::shared_ptr<const sl::Program> program_;
  ShadingEnv env_;
  std::unique_ptr<ShaderRun> run_;
};

// Compiles and returns the messages (for error tests).
sl::CompileResult compile_source(const std::string& src, const std::string& name = "test.sl");

}  // namespace reyes::test
