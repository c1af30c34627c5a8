#pragma once
// SHA-256 digests (lowercase hex), for content-addressed blobs and tile hashes.
#include <string>
#include <string_view>

namespace reyes {

std::string sha256_hex(std::string_view data);
bool is_sha256_hex(std::string_view s);

}  // namespace reyes
