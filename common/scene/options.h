#pragma once
// Frame-wide options: image, camera projection, sampling, filter, displays and limits.
#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/math.h"

namespace reyes {

enum class FilterKind { Box, Triangle, Gaussian, CatmullRom, Sinc, Mitchell };

struct FilterSpec {
  FilterKind kind = FilterKind::Gaussian;
  float xwidth = 2.0f, ywidth = 2.0f;
};

// Quantize and a Display's "quantize" [zero one min max]: an output value v becomes
// round(zero + v * (one - zero) + dither), clamped to [min, max]; one 0 means floats.
struct QuantizeSpec {
  float one = 255.0f, min = 0.0f, max = 255.0f, dither = 0.5f;
  float zero = 0.0f;
  bool is_float() const { return one == 0.0f && zero == 0.0f; }
};

// An arbitrary output variable: a Display whose mode names a variable ("N", "Cs",
// "float myval") gets `components` floats per sample at `offset` in each sample's AOV
// values (and each pixel's, in tiles), filtered like the colour.
constexpr int kMaxAovFloats = 256;  // AOV floats per pixel, all displays together
struct AovChannel {
  std::string name;
  int components = 1;
  int offset = 0;
};

struct DisplaySpec {
  std::string name;  // output file
  std::string type;  // "file", "tiff", "openexr", "png", "zfile", "framebuffer", ...
  std::string mode;  // "rgb", "rgba", "z", "a"
  std::map<std::string, std::string> string_params;  // e.g. "compression"
  std::optional<QuantizeSpec> quantize;
  bool from_framebuffer = false;  // a "framebuffer" display written as a file (no window system)
  // The variables an AOV display writes (its mode names them: "N", or a list such as
  // "rgba,N,float myval"), each with its place in a pixel's AOV floats; `mode` then keeps
  // only the rgb/rgba/z/a part of the list ("" when there is none).
  std::vector<AovChannel> aov;
  bool is_aov() const { return !aov.empty(); }
  // A deep OpenEXR image straight from the A-buffer (common/reyes/deep_resolve.h).
  bool is_deep() const { return type == "deepexr"; }
};

// Whether a frame's tiles must carry deep pixels: only when a display asks for them.
inline bool wants_deep(const std::vector<DisplaySpec>& displays) {
  return std::any_of(displays.begin(), displays.end(),
                     [](const DisplaySpec& d) { return d.is_deep(); });
}

// Whether a frame's image keeps each pixel's depth: only when a display writes it (a "z" in its
// mode, a depth image or a shadow map); tiles carry it either way.
inline bool wants_depth(const std::vector<DisplaySpec>& displays) {
  return std::any_of(displays.begin(), displays.end(), [](const DisplaySpec& d) {
    return d.mode.find('z') != std::string::npos || d.type == "zfile" || d.type == "shadow";
  });
}

// AOV floats per pixel that a frame's displays need (their tiles carry this many).
inline int display_aov_floats(const std::vector<DisplaySpec>& displays) {
  int n = 0;
  for (const DisplaySpec& d : displays)
    for (const AovChannel& c : d.aov) n = std::max(n, c.offset + c.components);
  return n;
}

// The most deep samples a pixel may hold ("deepsamples" at most; tile decoding refuses more).
constexpr int kMaxDeepSamplesPerPixel = 1 << 16;

constexpr int kOpaqueBucket = 32;

// Every limit a scene can hit. Defaults are documented in docs/LIMITS.md and each is
// overridable by Option "limits" "<name>".
struct Limits {
  // "bucketsize". Unless the scene gives one, a frame whose primitives are all opaque gets
  // kOpaqueBucket (fewer, larger buckets: less work per bucket), others these (the A-buffer's
  // fragments grow with a bucket's area). Either way the image is the same.
  int bucket_w = 16, bucket_h = 16;
  bool bucket_size_given = false;
  int gridsize = 256;        // "gridsize": micropolygons per grid
  int eyesplits = 10;        // "eyesplits": splits of a piece that straddles the eye plane
  int max_split_depth = 48;  // "splitdepth"
  long long max_image_pixels = 16384LL * 16384LL;  // "imagepixels"
  int max_pixel_samples = 64;                      // "pixelsamples": per axis
  float othreshold = 0.996f;                 // "othreshold": stop compositing once this opaque
  int max_fragments_per_sample = 1024;       // "fragments": layers kept per sample (after culling)
  int max_archive_depth = 64;                // "archivedepth"
  long long max_bucket_bytes = 512LL << 20;  // "bucketmemory"
  long long max_rib_bytes = 1LL << 30;       // "ribbytes"
  long long max_bucket_splits = 100000;      // "bucketsplits": splits one bucket may make
  int shader_loop = 10000000;     // "shaderloop": loop iterations of one shader on one grid
  int texture_memory_mib = 1024;  // "texturememory": the texture cache of a process, in MiB
  int grid_memory_mib = 128;      // "gridmemory": shaded grids kept for later buckets, in MiB
  int blobby_cells = 1 << 24;     // "blobbycells": lattice cells one Blobby is polygonized in
  int deep_samples = 1024;        // "deepsamples": deep samples per pixel of a deepexr display
};

enum class ProjectionKind { Perspective, Orthographic };

// Hider "hidden" "depthfilter": how the depths of a pixel's samples become its depth. Each
// sample's depth is its nearest surface's, or (midpoint) halfway between its nearest and its
// second nearest surfaces (Woo's midpoint shadow maps: no self-shadowing without a bias).
enum class DepthFilter { Min, Max, Average, Midpoint };

// The camera of a depth image, as shadow maps store it: world to camera space, and world
// to the screen ([-1,1]^2 over the image, y up). Column-vector matrices (glm).
struct DepthCamera {
  Mat4 camera_from_world{1.0};
  Mat4 screen_from_world{1.0};
};

struct Options {
  int xres = 640, yres = 480;
  // Option "searchpath" "shader": absolute folders, in order ("@" expands to the shipped
  // shaders/ folder, "&" to the previous value).
  std::vector<std::string> shader_path;
  // The same folders as the scene wrote them (relative ones not resolved), for messages: a
  // farm resolves relative folders against the scene's copy, a place the user never chose.
  std::vector<std::string> shader_path_written;
  // Option "searchpath" "texture": absolute folders, in order, then (added when the frame is
  // made) the folder of the scene's RIB file. Map names are looked up in these.
  std::vector<std::string> texture_path;
  // A farm job's: the folders maps are read in (its own, then those every worker shares);
  // outside them none is read. Empty: anywhere (the user's own machine).
  std::vector<std::string> map_roots;
  float pixel_aspect = 1.0f;
  std::optional<float> frame_aspect;
  std::optional<std::array<double, 4>> screen_window;  // left right bottom top
  std::array<double, 4> crop{0.0, 1.0, 0.0, 1.0};      // xmin xmax ymin ymax
  ProjectionKind projection = ProjectionKind::Orthographic;
  double fov = 90.0;
  double near_clip = 1e-10, far_clip = 1e30;
  int xsamples = 2, ysamples = 2;
  bool jitter = true;
  FilterSpec filter;
  float gain = 1.0f, gamma = 1.0f;
  QuantizeSpec quantize_rgba;
  std::map<std::string, QuantizeSpec> quantize_aov;  // Quantize "Cs" ...: by variable name
  std::vector<DisplaySpec> displays;
  // The variables AOV displays name, each once; their floats per sample, in this order.
  std::vector<AovChannel> aovs;
  int aov_floats() const { return aovs.empty() ? 0 : aovs.back().offset + aovs.back().components; }
  Limits limits;
  int frame_number = 0;
  double shutter_open = 0.0, shutter_close = 0.0;  // Shutter
  // DepthOfField fstop focallength focaldistance; fstop 0 (the default) means a pinhole.
  double fstop = 0.0, focal_length = 0.0, focal_distance = 0.0;
  DepthFilter depth_filter = DepthFilter::Min;
  float shadow_bias = 0.0f;      // Option "shadow" "bias": shadow() lookups that give no bias
  double relative_detail = 1.0;  // RelativeDetail: scales every level-of-detail choice
  DepthCamera depth_camera;      // written into depth images (zfile and shadow displays)
  bool depth_of_field() const { return fstop > 0.0 && focal_length > 0.0 && focal_distance > 0.0; }
};

// How a display quantizes: its own "quantize", else Quantize "rgba" when it writes colour,
// else Quantize for its (first) variable (none given: floats, as PRMan writes AOVs).
inline QuantizeSpec display_quantize(const DisplaySpec& d, const Options& o) {
  if (d.quantize) return *d.quantize;
  if (!d.is_aov() || !d.mode.empty()) return o.quantize_rgba;
  auto it = o.quantize_aov.find(d.aov.front().name);
  return it != o.quantize_aov.end() ? it->second : QuantizeSpec{0.0f, 0.0f, 0.0f, 0.0f};
}

}  // namespace reyes
