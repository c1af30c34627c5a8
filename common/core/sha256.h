#pragma once
// SHA-256 digests (lowercase hex), for content-addressed blobs and tile hashes.
#include <memory>
#include <string>
#include <string_view>

namespace reyes {

std::string sha256_hex(std::string_view data);
bool is_sha256_hex(std::string_view s);

// An incremental SHA-256: update() any number of times, then hex() once. Holds only the
// hash state (no copy of the data), so a stream of any length hashes in constant memory.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(std::string_view data);
  std::string hex();  // finishes the hash; call once

 private:
  struct Ctx;
  std::unique_ptr<Ctx> ctx_;
};

}  // namespace reyes
