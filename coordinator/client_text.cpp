#include "coordinator/client_text.h"

#include <algorithm>
#include <string_view>
#include <vector>

namespace reyes {

namespace {

// Replaces every `from` in `text` by `to` (bounded: one pass, left to right).
void replace_all(std::string& text, std::string_view from, std::string_view to) {
  if (from.empty()) return;
  std::string out;
  size_t pos = 0;
  for (size_t hit; (hit = text.find(from, pos)) != std::string::npos; pos = hit + from.size())
    out.append(text, pos, hit - pos).append(to);
  out.append(text, pos, std::string::npos);
  text.swap(out);
}

// The data directory as messages may spell it (absolute, canonical), longest first so that
// one spelling inside another goes last. A relative spelling is not used: it could match
// ordinary words.
std::vector<std::string> spellings(const std::filesystem::path& data_dir) {
  std::error_code ec;
  std::vector<std::string> out;
  auto add = [&out](std::string d) {
    while (d.size() > 1 && d.back() == '/') d.pop_back();
    if (d.size() > 1 && d.front() == '/' && std::find(out.begin(), out.end(), d) == out.end())
      out.push_back(d);
  };
  add(data_dir.lexically_normal().string());
  if (auto abs = std::filesystem::absolute(data_dir, ec); !ec) add(abs.lexically_normal().string());
  if (auto canon = std::filesystem::weakly_canonical(data_dir, ec); !ec) add(canon.string());
  std::sort(out.begin(), out.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  return out;
}

// Removes "<dir>/scenes/<key>/" and names "<dir>/scenes/<key>" "<bundle>".
void strip_bundle_folders(std::string& text, const std::string& dir) {
  const std::string scenes = dir + "/scenes/";
  for (size_t guard = 0, at; guard < 10000 && (at = text.find(scenes)) != std::string::npos;
       ++guard) {
    size_t key_end = text.find_first_of("/ ;:)\"'\n", at + scenes.size());
    if (key_end == std::string::npos) key_end = text.size();
    bool slash = key_end < text.size() && text[key_end] == '/';
    text.replace(at, key_end - at + (slash ? 1 : 0), slash ? "" : "<bundle>");
  }
}

}  // namespace

std::string without_data_dir(std::string text, const std::filesystem::path& data_dir) {
  if (text.empty()) return text;
  for (const std::string& d : spellings(data_dir)) {
    strip_bundle_folders(text, d);
    replace_all(text, d, "<data-dir>");
  }
  return text;
}

}  // namespace reyes
