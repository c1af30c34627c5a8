#include "common/rib/scene_folder.h"

namespace reyes {

namespace {
bool climbs(const std::filesystem::path& rel) {
  return rel.empty() || *rel.begin() == ".." || rel == ".";
}
}  // namespace

SceneFile resolve_scene_file(const std::filesystem::path& root,
                             const std::filesystem::path& folder, const std::string& name) {
  SceneFile f;
  f.path = (folder / name).lexically_normal();
  std::filesystem::path rel = f.path.lexically_relative(root);
  f.bundle_path = rel.generic_string();
  f.named_inside = !climbs(rel);
  if (!f.named_inside) return f;
  std::error_code ec;
  std::filesystem::path target = std::filesystem::weakly_canonical(f.path, ec);
  f.inside = !ec && !climbs(target.lexically_relative(root));
  return f;
}

std::string outside_scene_folder(const std::string& name) {
  return "\"" + name + "\" is outside the scene's folder; refused";
}

}  // namespace reyes
