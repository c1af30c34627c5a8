// texture(), environment(), shadow(), bump() and textureinfo(): the interface the texture
// layer fills in. Until it lands they give the RISpec results for a map that cannot be
// read (texture and environment 0, shadow 0 = unoccluded, bump no change, textureinfo 0)
// with one warning naming the map.
#include <algorithm>

#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"

namespace reyes::shadeops {

namespace {

void no_maps(ShaderRun& r, const sl::Instr& i, const char* what) {
  if (r.env().warn_once && !i.args.empty())
    r.env().warn_once(r.where(i.at) + ": " + what + "(\"" + r.str(i.args[0]) +
                      "\"): texture maps are not read yet; using " +
                      (std::string(what) == "shadow" ? "no occlusion" : "0"));
  if (i.dst < 0) return;
  for (int c = 0; c < r.comps(i.dst); ++c) std::fill_n(r.reg(i.dst, c), r.lanes(i.dst), 0.0f);
}

void op_texture(ShaderRun& r, const sl::Instr& i) { no_maps(r, i, "texture"); }
void op_environment(ShaderRun& r, const sl::Instr& i) { no_maps(r, i, "environment"); }
void op_shadow(ShaderRun& r, const sl::Instr& i) { no_maps(r, i, "shadow"); }
void op_bump(ShaderRun& r, const sl::Instr& i) { no_maps(r, i, "bump"); }
// bake(file, s, t, value) (a PRMan extension): nothing is written; returns the value.
void op_bake(ShaderRun& r, const sl::Instr& i) {
  if (r.env().warn_once)
    r.env().warn_once(r.where(i.at) + ": bake(\"" + r.str(i.args[0]) + "\") is not supported; nothing is written");
  const int v = i.args[3];
  for (int c = 0; c < r.comps(i.dst); ++c)
    for (int k = 0; k < r.lanes(i.dst); ++k) r.reg(i.dst, c)[k] = r.reg(v, c)[r.varying(v) ? k : 0];
}
void op_textureinfo(ShaderRun& r, const sl::Instr& i) {
  std::fill_n(r.reg(i.dst), r.lanes(i.dst), 0.0f);
}

}  // namespace

void register_texture(Registry& r) {
  r.add("ftexture", op_texture);
  r.add("ctexture", op_texture);
  r.add("fenvironment", op_environment);
  r.add("cenvironment", op_environment);
  r.add("fshadow", op_shadow);
  r.add("cshadow", op_shadow);
  r.add("bump", op_bump);
  r.add("textureinfo", op_textureinfo);
  r.add("bake", op_bake);
}

}  // namespace reyes::shadeops
