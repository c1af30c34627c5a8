#pragma once
// Texts the coordinator sends to clients (status messages, job errors) never show where its
// data lives: the folder a bundle is unpacked to becomes the bundle itself, and the data
// directory becomes "<data-dir>".
#include <filesystem>
#include <string>

namespace reyes {

// `text` with every spelling of `data_dir` (as given, absolute, canonical) replaced: a bundle
// folder `<data_dir>/scenes/<key>/` by nothing (paths become bundle-relative), the folder
// itself by "<bundle>", anything else under the data directory by "<data-dir>".
std::string without_data_dir(std::string text, const std::filesystem::path& data_dir);

}  // namespace reyes
