#include "cli/output_folder.h"

#include "common/net/names.h"

namespace reyes {

namespace {

// The rule `name` breaks as a relative output path, or "".
std::string name_rule(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxPathBytes)
    return "it is longer than " + std::to_string(kMaxPathBytes) + " bytes";
  if (has_control_chars(name)) return "it holds control characters";
  std::filesystem::path p(name);
  if (p.is_absolute() || name[0] == '/') return "absolute paths are not written";
  for (const auto& part : p)
    if (part == "..") return "names that climb out with \"..\" are not written";
  std::string file = p.filename().string();
  if (file.empty() || file == ".") return "it does not name a file";
  if (file.size() > kMaxOutputNameBytes)
    return "its file name is longer than " + std::to_string(kMaxOutputNameBytes) + " bytes";
  return "";
}

// True when no part of `rel` under `folder` is a symbolic link that dangles (writing
// through it would make its target, wherever that is).
bool no_dangling_links(const std::filesystem::path& folder, const std::filesystem::path& rel) {
  std::filesystem::path at = folder;
  for (const auto& part : rel) {
    at /= part;
    std::error_code ec;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(at, ec))) continue;
    if (std::filesystem::canonical(at, ec).empty() || ec) return false;
  }
  return true;
}

// True when `rel` under `folder` (after following the symbolic links that exist) is inside
// `folder`.
bool resolves_inside(const std::filesystem::path& folder, const std::filesystem::path& rel) {
  std::error_code ec;
  auto root = std::filesystem::weakly_canonical(folder, ec);
  if (ec) return false;
  auto full = std::filesystem::weakly_canonical(folder / rel, ec);
  if (ec || !no_dangling_links(folder, rel)) return false;
  auto inside = full.lexically_relative(root);
  return !inside.empty() && *inside.begin() != ".." && inside != ".";
}

std::string shown_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  auto abs = std::filesystem::weakly_canonical(folder, ec);
  return ec ? folder.string() : abs.string();
}

}  // namespace

std::filesystem::path output_folder(const std::string& override_path) {
  std::filesystem::path parent = std::filesystem::path(override_path).parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

std::optional<std::filesystem::path> path_inside(const std::filesystem::path& folder,
                                                 const std::string& name, std::string* why) {
  std::string rule = name_rule(name);
  const std::filesystem::path rel = std::filesystem::path(name).lexically_normal();
  if (rule.empty() && !resolves_inside(folder, rel))
    rule = "it leads out of the output folder through a symbolic link";
  if (rule.empty()) return folder / rel;
  if (why)
    *why = "refused to write \"" + log_escape(name, 120) + "\" from the coordinator: " + rule +
           " (outputs are written only inside " + shown_folder(folder) + ")";
  return std::nullopt;
}

}  // namespace reyes
