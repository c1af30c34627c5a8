// Colour functions (RISpec 3.2 section 15.3): ctransform between colour spaces.
#include <algorithm>

#include "common/shading/color_space.h"
#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"

namespace reyes::shadeops {

namespace {

bool space(ShaderRun& r, int reg, ColorSpace& cs) {
  if (parse_color_space(r.str(reg), cs)) return true;
  if (r.env().warn_once)
    r.env().warn_once(r.where(r.current().at) + ": unknown colour space \"" + r.str(reg) + "\"; using \"rgb\"");
  cs = ColorSpace::RGB;
  return false;
}

// ctransform(to, c) from rgb, or ctransform(from, to, c).
void op_ctransform(ShaderRun& r, const sl::Instr& i) {
  const int c = i.args.back();
  const int L = r.lanes(i.dst);
  for (int k = 0; k < 3; ++k) {
    const float* s = r.reg(c, k);
    float* d = r.reg(i.dst, k);
    for (int j = 0; j < L; ++j) d[j] = s[r.varying(c) ? j : 0];
  }
  float* ch[3] = {r.reg(i.dst, 0), r.reg(i.dst, 1), r.reg(i.dst, 2)};
  ColorSpace from = ColorSpace::RGB, to;
  if (i.args.size() == 3) space(r, i.args[0], from);
  space(r, i.args[i.args.size() == 3 ? 1 : 0], to);
  to_rgb(from, ch, static_cast<size_t>(L));
  from_rgb(to, ch, static_cast<size_t>(L));
}

}  // namespace

void register_color(Registry& r) { r.add("ctransform", op_ctransform); }

}  // namespace reyes::shadeops
