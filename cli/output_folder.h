#pragma once
// Where `reyes fetch` and `submit --wait` may write what a coordinator names. A coordinator
// (or anyone between it and the client on plaintext gRPC) is not trusted with the client's
// file system: its names are written only inside the output folder (the folder of -o, or
// the current one), and directories are made only there.
#include <filesystem>
#include <optional>
#include <string>

namespace reyes {

// The folder outputs go to: the folder of `override_path` (-o), or the current one.
std::filesystem::path output_folder(const std::string& override_path);

// `name` (a relative path from the coordinator) under `folder`, or nullopt with `why` naming
// it and the rule it breaks: empty, absolute, a `..` part, an empty or "." file name,
// control characters, too long, or leading out of `folder` through a symbolic link.
std::optional<std::filesystem::path> path_inside(const std::filesystem::path& folder,
                                                 const std::string& name, std::string* why);

}  // namespace reyes
