#pragma once
// The types of the RenderMan Shading Language: the base types, fixed-size arrays, and the
// uniform/varying storage class. Shared by every compiler stage and by the VM.
#include <cstdint>
#include <string>

namespace reyes::sl {

enum class Base : uint8_t { Void, Float, Point, Vector, Normal, Color, Matrix, String, Bool };

inline bool is_triple(Base b) {
  return b == Base::Point || b == Base::Vector || b == Base::Normal || b == Base::Color;
}
// point, vector and normal convert into one another freely; colour only from float.
inline bool is_spatial(Base b) { return b == Base::Point || b == Base::Vector || b == Base::Normal; }

// Floats per element: 1, 3 or 16; strings and bools take one slot.
inline int components(Base b) {
  if (is_triple(b)) return 3;
  if (b == Base::Matrix) return 16;
  return b == Base::Void ? 0 : 1;
}

struct Type {
  Base base = Base::Void;
  int array_len = 0;  // 0: not an array; -1: an array of any length (function parameters)
  bool varying = false;

  bool is_array() const { return array_len != 0; }
  Type element() const { return Type{base, 0, varying}; }
  bool same_shape(const Type& o) const { return base == o.base && array_len == o.array_len; }
};

inline const char* base_name(Base b) {
  switch (b) {
    case Base::Void: return "void";
    case Base::Float: return "float";
    case Base::Point: return "point";
    case Base::Vector: return "vector";
    case Base::Normal: return "normal";
    case Base::Color: return "color";
    case Base::Matrix: return "matrix";
    case Base::String: return "string";
    case Base::Bool: return "boolean";
  }
  return "?";
}

inline std::string type_name(const Type& t) {
  std::string s = base_name(t.base);
  if (t.array_len > 0) s += "[" + std::to_string(t.array_len) + "]";
  if (t.array_len < 0) s += "[]";
  return s;
}

inline bool parse_base(const std::string& w, Base& out) {
  static constexpr struct { const char* n; Base b; } kNames[] = {
      {"float", Base::Float},   {"point", Base::Point},   {"vector", Base::Vector},
      {"normal", Base::Normal}, {"color", Base::Color},   {"matrix", Base::Matrix},
      {"string", Base::String}, {"void", Base::Void}};
  for (const auto& e : kNames)
    if (w == e.n) {
      out = e.b;
      return true;
    }
  return false;
}

}  // namespace reyes::sl
