#pragma once
// `reyes shader check FILE.sl [-I DIR]... [--json]`: compiles a shader and prints its
// errors and warnings, or its type, name and parameters with their defaults (as sloinfo
// and aqsltell do).
#include <string>
#include <vector>

namespace reyes {

int run_shader_check(const std::string& file, const std::vector<std::string>& include_dirs, bool json);

}  // namespace reyes
