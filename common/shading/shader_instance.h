#pragma once
// A compiled shader bound at a RIB request (Surface, LightSource, Displacement, ...): the
// program, the parameter values the request gave (converted to the shader's own types,
// points/vectors/normals taken from the shader's space into camera space), and that space.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/core/diagnostics.h"
#include "common/core/math.h"
#include "common/sl/program.h"

namespace reyes {

class ParamList;
class ShaderRun;
struct GridUserVar;

struct ShaderInstance {
  struct Value {
    int param = -1;  // index into program->params
    std::vector<float> f;
    std::string s;
  };
  std::shared_ptr<const sl::Program> program;
  std::vector<Value> values;
  Mat4 camera_from_shader{1.0};
  SourceLoc loc;

  const std::string& name() const { return program->name; }
  const Value* value_of(const std::string& param) const;
  // Sets the bound values into `run`; primitive variables with a parameter's name (and
  // type) override it, per point.
  void bind(ShaderRun& run, const std::vector<GridUserVar>* primvars) const;
};

// Binds `params` to `program`: each name the shader declares takes its value; other names
// stay unused (the caller reports them). A value of the wrong size is a warning through
// `warn`, and the parameter keeps its default.
std::shared_ptr<const ShaderInstance> make_shader_instance(
    std::shared_ptr<const sl::Program> program, const ParamList& params, const Mat4& camera_from_shader,
    const SourceLoc& loc, const std::function<void(const std::string&)>& warn);

}  // namespace reyes
