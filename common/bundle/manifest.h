#pragma once
// A bundle: the scene file and every file it references, each named by a relative path
// and its SHA-256. Paths are checked so a bundle stays a closed world.
#include <functional>
#include <string>
#include <vector>

namespace reyes {

struct BundleEntry {
  std::string path;    // relative, '/' separated
  std::string digest;  // SHA-256 hex
  long long size = 0;
};

struct Manifest {
  std::string scene;  // one of the entries' paths
  std::vector<BundleEntry> files;

  // One line per file: "digest size path"; the first line is "scene PATH".
  std::string serialize() const;
  static bool parse(const std::string& text, Manifest& out, std::string* error);
};

// A safe relative path: not empty, not absolute, no "..", ".", empty components or NUL.
bool is_safe_bundle_path(const std::string& path);
// Checks every path and digest and that the scene is in the bundle; returns an error text or "".
// Sizes are declared by the client: negative ones are refused, and their sum is checked
// against the limit without overflowing.
std::string validate_manifest(const Manifest& m, long long max_total_bytes, size_t max_files);

// The size in bytes of a stored blob, or -1 when it is not stored.
using StoredSize = std::function<long long(const std::string& digest)>;
// Checks the declared sizes against the blobs really received: each file's declared size
// must be its blob's, and the real total must stay within the limit. "" or an error text.
std::string check_received_sizes(const Manifest& m, const StoredSize& stored_size,
                                 long long max_total_bytes);

}  // namespace reyes
