// SceneBuilder: object instancing (ObjectBegin/End/Instance) and archives (ReadArchive,
// inline ArchiveBegin/End). Both record requests and replay them on use.
#include "common/rib/scene_builder.h"
#include "common/rib/scene_folder.h"
#include "common/rib/scene_builder_state.h"

namespace reyes {

void SceneBuilder::ObjectBegin(const RibRequest& req) {
  std::string handle = take_handle(req, 0);
  auto& rec = st_->objects[handle];
  rec.clear();
  st_->recording = &rec;
  st_->recording_depth = 0;
}

void SceneBuilder::ObjectEnd(const RibRequest& req) {
  throw SceneError(req.loc, req.name, "without a matching ObjectBegin");
}

void SceneBuilder::ArchiveBegin(const RibRequest& req) {
  std::string name = take_string(req, 0, "archive name");
  auto& rec = st_->archives[name];
  rec.clear();
  st_->recording = &rec;
  st_->recording_depth = 0;
}

void SceneBuilder::ArchiveEnd(const RibRequest& req) {
  throw SceneError(req.loc, req.name, "without a matching ArchiveBegin");
}

void SceneBuilder::ObjectInstance(const RibRequest& req) {
  std::string handle = take_handle(req, 0);
  auto it = st_->objects.find(handle);
  if (it == st_->objects.end())
    throw SceneError(req.loc, req.name, "unknown object handle " + handle);
  if (st_->replay_depth >= st_->options.limits.max_archive_depth)
    throw SceneError(req.loc, req.name,
                     "instances nest deeper than limit \"archivedepth\" (" +
                         std::to_string(st_->options.limits.max_archive_depth) + ")");
  // The object sees the current attributes and transform; its own changes stay inside.
  const std::vector<RibRequest> body = it->second;  // copy: the body may redefine objects
  ++st_->replay_depth;
  size_t depth = st_->stack.size(), blocks = st_->blocks.size();
  st_->stack.push_back(st_->top());
  for (const RibRequest& r : body) request(r);
  st_->stack.resize(depth);
  st_->blocks.resize(blocks);
  --st_->replay_depth;
}

void SceneBuilder::ReadArchive(const RibRequest& req) {
  std::string name = take_string(req, 0, "archive name");
  int limit = st_->options.limits.max_archive_depth;
  if (st_->archive_depth >= limit)
    throw SceneError(req.loc, req.name,
                     "archives nest deeper than limit \"archivedepth\" (" + std::to_string(limit) +
                         "); does \"" + name + "\" include itself?");
  if (auto it = st_->archives.find(name); it != st_->archives.end()) {
    const std::vector<RibRequest> body = it->second;
    ++st_->archive_depth;
    for (const RibRequest& r : body) request(r);
    --st_->archive_depth;
    return;
  }
  std::filesystem::path rel(name);
  if (rel.is_absolute())
    throw SceneError(
        req.loc, req.name,
        "absolute path \"" + name + "\" refused: archives resolve inside the scene's folder");
  std::filesystem::path base =
      st_->file_stack.empty() ? root_dir_ : st_->file_stack.back().parent_path();
  SceneFile file = resolve_scene_file(root_dir_, base, name);
  if (!file.inside) throw SceneError(req.loc, req.name, outside_scene_folder(name));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file.path, ec))
    throw SceneError(req.loc, req.name, "archive \"" + name + "\" not found (looked for " +
                                            file.bundle_path + " in the scene's folder)");
  ++st_->archive_depth;
  try {
    parse_file(file.path);
  } catch (...) {
    --st_->archive_depth;
    throw;
  }
  --st_->archive_depth;
}

}  // namespace reyes
