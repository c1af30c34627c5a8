#include <vector>

#include "common/shading/shadeops.h"
#include "common/sl/builtins.h"

namespace reyes::shadeops {

namespace {

std::vector<OpFn> build() {
  Registry r;
  register_math(r);
  register_geometry(r);
  register_color(r);
  register_noise(r);
  register_string(r);
  register_lighting(r);
  register_texture(r);
  register_state(r);
  const auto& table = sl::builtins();
  std::vector<OpFn> out(table.size(), nullptr);
  for (size_t i = 0; i < table.size(); ++i) {
    auto it = r.fns.find(table[i].impl);
    if (it != r.fns.end()) out[i] = it->second;
  }
  return out;
}

}  // namespace

OpFn find(int builtin_index) {
  static const std::vector<OpFn> kTable = build();  // immutable once built
  if (builtin_index < 0 || builtin_index >= static_cast<int>(kTable.size())) return nullptr;
  return kTable[builtin_index];
}

}  // namespace reyes::shadeops
