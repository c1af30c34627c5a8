#include "common/bundle/bundle_packer.h"

#include <set>

#include "common/core/sha256.h"
#include "common/rib/parser.h"
#include "common/rib/tokenizer.h"

namespace reyes {

namespace {

// Records the files a RIB file names, without building a scene.
class ReferenceCollector : public RibTarget {
 public:
  std::vector<std::string> names;
  void request(const RibRequest& r) override {
    if (r.name == "ReadArchive" && !r.args.empty() && r.args[0].is_string())
      names.push_back(r.args[0].string);
    if (r.name == "Procedural" && r.args.size() >= 2 && r.args[0].is_string() &&
        r.args[0].string == "DelayedReadArchive" && !r.args[1].as_strings().empty())
      names.push_back(r.args[1].as_strings()[0]);
  }
  void syntax_error(const SourceLoc&, const std::string&) override {}  // the render reports them
};

}  // namespace

bool pack_scene(const std::filesystem::path& scene, PackedBundle& out, std::string* error,
                long long max_total_bytes) {
  std::error_code ec;
  std::filesystem::path root = std::filesystem::weakly_canonical(scene, ec).parent_path();
  std::filesystem::path top = std::filesystem::weakly_canonical(scene, ec);
  out = PackedBundle{};
  std::vector<std::filesystem::path> todo = {top};
  std::set<std::filesystem::path> seen;
  long long total = 0;
  while (!todo.empty()) {
    std::filesystem::path file = todo.back();
    todo.pop_back();
    if (!seen.insert(file).second) continue;
    auto data = read_whole_file(file);
    if (!data) {
      if (error) *error = file.string() + ": cannot read";
      return false;
    }
    total += static_cast<long long>(data->size());
    if (total > max_total_bytes) {
      if (error) *error = "bundle exceeds " + std::to_string(max_total_bytes) + " bytes";
      return false;
    }
    std::string rel = std::filesystem::relative(file, root, ec).generic_string();
    BundleEntry e{rel, sha256_hex(*data), static_cast<long long>(data->size())};
    out.manifest.files.push_back(e);
    out.blobs[e.digest] = *data;
    // Follow the archives it names; names that are not files may be inline archives.
    std::string text;
    try {
      text = read_rib_file(file.string(), 1LL << 31);
    } catch (const std::exception&) {
      continue;
    }
    ReferenceCollector refs;
    parse_rib(text, file.string(), refs);
    for (const std::string& name : refs.names) {
      std::filesystem::path p(name);
      if (p.is_absolute()) continue;  // refused by the scene builder with a clear message
      std::filesystem::path full = std::filesystem::weakly_canonical(file.parent_path() / p, ec);
      if (ec || !std::filesystem::is_regular_file(full, ec)) continue;
      auto inside = std::filesystem::relative(full, root, ec);
      if (ec || inside.empty() || *inside.begin() == "..") continue;  // refused at render time
      todo.push_back(full);
    }
  }
  out.manifest.scene = std::filesystem::relative(top, root, ec).generic_string();
  return true;
}

bool materialize_bundle(const Manifest& m, const BlobStore& store, const std::filesystem::path& dir,
                        std::string* error) {
  for (const auto& f : m.files) {
    if (!is_safe_bundle_path(f.path)) {
      if (error) *error = "unsafe path in bundle: \"" + f.path + "\"";
      return false;
    }
    std::filesystem::path dst = dir / f.path;
    std::error_code ec;
    if (std::filesystem::is_regular_file(dst, ec)) continue;  // already written (same digest)
    auto data = store.get(f.digest);
    if (!data || sha256_hex(*data) != f.digest) {
      if (error) *error = "blob for \"" + f.path + "\" is missing or corrupt";
      return false;
    }
    if (!write_file_durably(dst, *data)) {
      if (error) *error = "cannot write " + dst.string();
      return false;
    }
  }
  return true;
}

}  // namespace reyes
