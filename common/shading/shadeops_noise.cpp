// noise, pnoise and cellnoise over a grid (RISpec 3.2 section 15.1), on the kernels of
// noise.cpp. The argument types choose the dimension: float 1, (float, float) 2, point 3,
// (point, float) 4.
#include <vector>

#include "common/shading/noise.h"
#include "common/shading/shadeops.h"
#include "common/shading/vm_kernels.h"

namespace reyes::shadeops {

namespace {

// Broadcasts the coordinates of registers `regs` (floats or triples) into arrays of L.
int gather(const ShaderRun& r, const std::vector<int>& regs, int L, std::vector<std::vector<float>>& out) {
  out.clear();
  for (int reg : regs) {
    for (int c = 0; c < r.comps(reg); ++c) {
      std::vector<float> v(L);
      const float* s = r.reg(reg, c);
      for (int k = 0; k < L; ++k) v[k] = s[r.varying(reg) ? k : 0];
      out.push_back(std::move(v));
    }
  }
  return static_cast<int>(out.size());
}

enum class Kind { Noise, Cell, Periodic };

void run_noise(ShaderRun& r, const sl::Instr& i, Kind kind) {
  const int L = r.lanes(i.dst);
  std::vector<int> pos, per;
  if (kind == Kind::Periodic) {
    // (p, period) or (p, t, pp, pt): the first half are coordinates.
    const size_t half = i.args.size() / 2;
    pos.assign(i.args.begin(), i.args.begin() + half);
    per.assign(i.args.begin() + half, i.args.end());
  } else {
    pos = i.args;
  }
  std::vector<std::vector<float>> in, period;
  const int dims = gather(r, pos, L, in);
  std::vector<const float*> inp, perp;
  for (auto& v : in) inp.push_back(v.data());
  if (kind == Kind::Periodic) {
    gather(r, per, L, period);
    for (auto& v : period) perp.push_back(v.data());
  }
  const int channels = r.comps(i.dst);
  float* out[3] = {r.reg(i.dst, 0), channels > 1 ? r.reg(i.dst, 1) : nullptr,
                   channels > 2 ? r.reg(i.dst, 2) : nullptr};
  const size_t n = static_cast<size_t>(L);
  if (kind == Kind::Noise) noise(dims, inp.data(), n, channels, out);
  else if (kind == Kind::Cell) cellnoise(dims, inp.data(), n, channels, out);
  else pnoise(dims, inp.data(), perp.data(), n, channels, out);
}

void op_noise(ShaderRun& r, const sl::Instr& i) { run_noise(r, i, Kind::Noise); }
void op_cellnoise(ShaderRun& r, const sl::Instr& i) { run_noise(r, i, Kind::Cell); }
void op_pnoise(ShaderRun& r, const sl::Instr& i) { run_noise(r, i, Kind::Periodic); }

}  // namespace

void register_noise(Registry& r) {
  r.add("noise", op_noise);
  r.add("cellnoise", op_cellnoise);
  r.add("pnoise", op_pnoise);
}

}  // namespace reyes::shadeops
