#include "common/shading/vm_shaders.h"

#include "common/shading/grid_binding.h"
#include "common/shading/grid_lights.h"

namespace reyes {

namespace {

class VmSurface : public SurfaceShader {
 public:
  explicit VmSurface(std::shared_ptr<const ShaderInstance> inst) : inst_(std::move(inst)) {}
  const std::string& name() const override { return inst_->name(); }

  void shade(Grid& g, const ShadeContext& ctx) const override {
    ShadingEnv env = make_shading_env(g, ctx);
    env.camera_from_shader = inst_->camera_from_shader;
    GridLights lights(ctx.lights);
    env.lights = &lights;
    ShaderRun run(inst_->program, env);
    bind_grid_globals(run, g, ctx.perspective);
    inst_->bind(run, &g.user);
    run.run();
    read_triple(run, "Ci", g.Ci);
    read_triple(run, "Oi", g.Oi);
  }

 private:
  std::shared_ptr<const ShaderInstance> inst_;
};

}  // namespace

std::shared_ptr<const SurfaceShader> make_vm_surface(std::shared_ptr<const ShaderInstance> inst) {
  return std::make_shared<VmSurface>(std::move(inst));
}

void run_displacement(const ShaderInstance& inst, Grid& g, const ShadeContext& ctx) {
  ShadingEnv env = make_shading_env(g, ctx);
  env.camera_from_shader = inst.camera_from_shader;
  ShaderRun run(inst.program, env);
  bind_grid_globals(run, g, ctx.perspective);
  inst.bind(run, &g.user);
  run.run();
  read_triple(run, "P", g.P);
  read_triple(run, "N", g.N);
}

}  // namespace reyes
