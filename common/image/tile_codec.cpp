#include "common/image/tile_codec.h"

#include <cstdint>
#include <cstring>

namespace reyes {

namespace {
constexpr uint32_t kMagic = 0x454c4954;  // "TILE"
constexpr uint32_t kVersion = 1;

void put32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
uint32_t get32(const std::string& s, size_t off) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<unsigned char>(s[off + i])) << (8 * i);
  return v;
}
void put_floats(std::string& s, const std::vector<float>& v) {
  for (float f : v) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put32(s, bits);
  }
}
}  // namespace

std::string encode_tile(const Tile& t) {
  std::string s;
  s.reserve(28 + t.rgba.size() * 4 + t.z.size() * 4);
  put32(s, kMagic);
  put32(s, kVersion);
  put32(s, static_cast<uint32_t>(t.rect.x0));
  put32(s, static_cast<uint32_t>(t.rect.y0));
  put32(s, static_cast<uint32_t>(t.rect.x1));
  put32(s, static_cast<uint32_t>(t.rect.y1));
  put_floats(s, t.rgba);
  put_floats(s, t.z);
  return s;
}

std::optional<Tile> decode_tile(const std::string& s, size_t max_pixels, std::string* error) {
  auto fail = [&](const char* m) -> std::optional<Tile> {
    if (error) *error = m;
    return std::nullopt;
  };
  if (s.size() < 24) return fail("tile too short");
  if (get32(s, 0) != kMagic) return fail("not a tile");
  if (get32(s, 4) != kVersion) return fail("unknown tile version");
  Tile t;
  t.rect = {int32_t(get32(s, 8)), int32_t(get32(s, 12)), int32_t(get32(s, 16)),
            int32_t(get32(s, 20))};
  if (t.rect.empty()) return fail("empty tile rectangle");
  size_t n = t.pixels();
  if (n > max_pixels) return fail("tile larger than the limit");
  if (s.size() != 24 + n * 20) return fail("tile size does not match its rectangle");
  t.rgba.resize(n * 4);
  t.z.resize(n);
  std::memcpy(t.rgba.data(), s.data() + 24, n * 16);
  std::memcpy(t.z.data(), s.data() + 24 + n * 16, n * 4);
  return t;
}

}  // namespace reyes
