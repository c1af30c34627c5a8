#pragma once
// Packs a scene for the farm: the RIB file and every file it references (ReadArchive and
// DelayedReadArchive, followed recursively; later shaders and textures), as
// content-addressed blobs. Only files inside the scene's folder can be packed.
#include <filesystem>
#include <map>
#include <string>

#include "common/bundle/blob_store.h"
#include "common/bundle/manifest.h"

namespace reyes {

struct PackedBundle {
  Manifest manifest;
  std::map<std::string, std::string> blobs;  // digest -> contents
};

// Returns false with `error` set when a file cannot be read or a limit is exceeded.
bool pack_scene(const std::filesystem::path& scene, PackedBundle& out, std::string* error,
                long long max_total_bytes = 4LL << 30);

// Writes a manifest's files from `store` under `dir`; false with `error` on a missing or
// corrupt blob or an unsafe path.
bool materialize_bundle(const Manifest& m, const BlobStore& store, const std::filesystem::path& dir,
                        std::string* error);

}  // namespace reyes
