#pragma once
// The one rule for the files a scene names (ReadArchive, DelayedReadArchive), shared by the
// scene builder (`reyes render --local`, the coordinator, workers) and the bundle packer
// (`reyes submit`), so that a scene behaves the same everywhere:
//   - a name resolves lexically from the folder of the file that names it, as named (a
//     symbolic link keeps its own name and folder), and must stay in the scene's folder;
//   - a name that is, or leads through, a symbolic link is followed when the link resolves
//     inside the scene's folder (the file is packed under the name as written), and refused
//     with the same message as a climbing name when it resolves outside.
#include <filesystem>
#include <string>

namespace reyes {

struct SceneFile {
  std::filesystem::path path;  // absolute, lexically normal, under the scene folder as named
  std::string bundle_path;     // `path` relative to the scene folder, '/'-separated
  bool named_inside = false;   // as named
  bool inside = false;         // as named and where its links lead
};

// `name` named from `folder` (absolute, under `root`); `root` is the scene's folder,
// absolute and canonical. Absolute names are for the caller to refuse.
SceneFile resolve_scene_file(const std::filesystem::path& root,
                             const std::filesystem::path& folder, const std::string& name);

// The message for a name that is not inside: the same on every path (no local folder in it).
std::string outside_scene_folder(const std::string& name);

}  // namespace reyes
