#include "common/bundle/manifest.h"

#include <set>
#include <sstream>

#include "common/core/sha256.h"

namespace reyes {

std::string Manifest::serialize() const {
  std::ostringstream out;
  out << "scene " << scene << "\n";
  for (const auto& f : files) out << f.digest << " " << f.size << " " << f.path << "\n";
  return out.str();
}

bool Manifest::parse(const std::string& text, Manifest& m, std::string* error) {
  std::istringstream in(text);
  std::string line;
  m = Manifest{};
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (first) {
      if (line.rfind("scene ", 0) != 0) {
        if (error) *error = "manifest does not start with the scene";
        return false;
      }
      m.scene = line.substr(6);
      first = false;
      continue;
    }
    std::istringstream ls(line);
    BundleEntry e;
    ls >> e.digest >> e.size;
    std::getline(ls, e.path);
    if (!e.path.empty() && e.path[0] == ' ') e.path.erase(0, 1);
    if (!ls && e.path.empty()) {
      if (error) *error = "bad manifest line: " + line;
      return false;
    }
    m.files.push_back(e);
  }
  return !first;
}

bool is_safe_bundle_path(const std::string& p) {
  if (p.empty() || p.size() > 4096 || p[0] == '/' || p.find('\0') != std::string::npos ||
      p.find('\\') != std::string::npos)
    return false;
  size_t start = 0;
  while (start <= p.size()) {
    size_t end = p.find('/', start);
    if (end == std::string::npos) end = p.size();
    std::string part = p.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

namespace {
// Adds size to *total unless the sum would pass limit (checked before adding, so it cannot
// overflow whatever the sizes are); false when it would.
bool add_within(long long* total, long long size, long long limit) {
  if (size > limit - *total) return false;
  *total += size;
  return true;
}
std::string over_limit(long long limit) {
  return "bundle holds more bytes than the limit of " + std::to_string(limit);
}
}  // namespace

std::string validate_manifest(const Manifest& m, long long max_total_bytes, size_t max_files) {
  if (m.files.size() > max_files)
    return "bundle has " + std::to_string(m.files.size()) + " files, over the limit of " +
           std::to_string(max_files);
  long long total = 0;
  std::set<std::string> paths;
  for (const auto& f : m.files) {
    if (!is_safe_bundle_path(f.path)) return "unsafe path in bundle: \"" + f.path + "\"";
    if (!is_sha256_hex(f.digest)) return "bad digest for \"" + f.path + "\"";
    if (f.size < 0) return "bad size for \"" + f.path + "\"";
    if (!paths.insert(f.path).second) return "duplicate path in bundle: \"" + f.path + "\"";
    if (!add_within(&total, f.size, max_total_bytes)) return over_limit(max_total_bytes);
  }
  if (!paths.count(m.scene)) return "the scene \"" + m.scene + "\" is not in the bundle";
  return "";
}

std::string check_received_sizes(const Manifest& m, const StoredSize& stored_size,
                                 long long max_total_bytes) {
  long long total = 0;
  for (const auto& f : m.files) {
    long long real = stored_size(f.digest);
    if (real < 0) return "blob for \"" + f.path + "\" was not uploaded";
    if (real != f.size)
      return "\"" + f.path + "\" is declared as " + std::to_string(f.size) +
             " bytes but its blob holds " + std::to_string(real);
    if (!add_within(&total, real, max_total_bytes)) return over_limit(max_total_bytes);
  }
  return "";
}

}  // namespace reyes
