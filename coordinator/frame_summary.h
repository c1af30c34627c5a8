#pragma once
// A scene analysis as text: what the coordinator keeps of a scene (each frame's number,
// image, buckets and what writing its displays needs) or its errors. Written by the
// analysis child process and cached under the data dir, so a job is never analysed twice.
#include <optional>
#include <string>

#include "coordinator/scene_analysis.h"

namespace reyes {

std::string encode_analysis(const SceneAnalysis& a);
// nullopt (with error) when the text is not an analysis this build wrote.
std::optional<SceneAnalysis> decode_analysis(const std::string& text, std::string* error);

}  // namespace reyes
