#include "common/rib/scene_builder.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "common/rib/parser.h"
#include "common/rib/request_kinds.h"
#include "common/rib/scene_builder_state.h"
#include "common/rib/tokenizer.h"
#include "common/shading/shader_library.h"
#include "common/shading/surface_shader.h"

namespace reyes {

size_t take_numbers(const RibRequest& req, size_t first, size_t count, std::vector<double>& out) {
  out.clear();
  size_t i = first;
  while (out.size() < count && i < req.args.size() && req.args[i].is_numeric()) {
    for (double v : req.args[i].as_numbers()) out.push_back(v);
    ++i;
  }
  if (out.size() < count)
    throw SceneError(
        req.loc, req.name,
        "expected " + std::to_string(count) + " numbers, got " + std::to_string(out.size()));
  for (size_t k = 0; k < count; ++k)
    if (!std::isfinite(out[k]))
      throw SceneError(req.loc, req.name, "argument " + std::to_string(k + 1) + " is not finite");
  out.resize(count);
  return i;
}

std::string take_string(const RibRequest& req, size_t index, const char* what) {
  if (index >= req.args.size() || !req.args[index].is_string())
    throw SceneError(req.loc, req.name, std::string("expected ") + what + " (a string)");
  return req.args[index].string;
}

std::vector<int> take_ints(const RibRequest& req, size_t index, const char* what) {
  if (index >= req.args.size() || !req.args[index].is_numeric())
    throw SceneError(req.loc, req.name,
                     std::string("expected ") + what + " (an array of integers)");
  std::vector<int> out;
  for (double v : req.args[index].as_numbers()) {
    if (v != std::floor(v) || std::abs(v) > 2e9)
      throw SceneError(req.loc, req.name, std::string(what) + " holds a non-integer");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::string take_handle(const RibRequest& req, size_t index) {
  if (index >= req.args.size()) throw SceneError(req.loc, req.name, "missing handle");
  const RibValue& v = req.args[index];
  if (v.is_string()) return v.string;
  auto nums = v.as_numbers();
  if (nums.size() != 1)
    throw SceneError(req.loc, req.name, "handle must be one number or a string");
  constexpr double kMaxHandle = 9007199254740992.0;  // 2^53: integers a double holds exactly
  if (!(std::fabs(nums[0]) <= kMaxHandle))
    throw SceneError(req.loc, req.name, "numeric handle must be an integer within +-2^53");
  return std::to_string(static_cast<long long>(nums[0]));
}

SceneBuilder::SceneBuilder(std::filesystem::path root_dir, Diagnostics& diag,
                           std::shared_ptr<sl::CompileCache> shaders)
    : st_(std::make_unique<State>()),
      root_dir_(std::move(root_dir)),
      diag_(diag),
      shaders_(std::make_unique<ShaderLibrary>(std::move(shaders))) {
  State::GraphicsState gs;
  gs.attrs = std::make_shared<Attributes>();
  gs.attrs->surface = default_surface();
  gs.attrs->ubasis = gs.attrs->vbasis = *standard_basis("bezier");
  st_->stack.push_back(gs);
  std::error_code ec;
  auto canon = std::filesystem::weakly_canonical(root_dir_, ec);
  if (!ec) root_dir_ = canon;
}

SceneBuilder::~SceneBuilder() = default;

const std::map<std::string, SceneBuilder::Handler>& SceneBuilder::handlers() {
  static const std::map<std::string, Handler> table = {
      {"Format", &SceneBuilder::Format},
      {"FrameAspectRatio", &SceneBuilder::FrameAspectRatio},
      {"ScreenWindow", &SceneBuilder::ScreenWindow},
      {"CropWindow", &SceneBuilder::CropWindow},
      {"Projection", &SceneBuilder::Projection},
      {"Clipping", &SceneBuilder::Clipping},
      {"PixelSamples", &SceneBuilder::PixelSamples},
      {"PixelFilter", &SceneBuilder::PixelFilter},
      {"Exposure", &SceneBuilder::Exposure},
      {"Quantize", &SceneBuilder::Quantize},
      {"Display", &SceneBuilder::Display},
      {"Hider", &SceneBuilder::Hider},
      {"Option", &SceneBuilder::Option},
      {"FrameBegin", &SceneBuilder::FrameBegin},
      {"FrameEnd", &SceneBuilder::FrameEnd},
      {"WorldBegin", &SceneBuilder::WorldBegin},
      {"WorldEnd", &SceneBuilder::WorldEnd},
      {"ErrorHandler", &SceneBuilder::ErrorHandler},
      {"Declare", &SceneBuilder::Declare},
      {"version", &SceneBuilder::Ignored},
      {"Shutter", &SceneBuilder::Shutter},
      {"ArchiveRecord", &SceneBuilder::Ignored},
      {"Identity", &SceneBuilder::Identity},
      {"Transform", &SceneBuilder::Transform},
      {"ConcatTransform", &SceneBuilder::ConcatTransform},
      {"Translate", &SceneBuilder::Translate},
      {"Rotate", &SceneBuilder::Rotate},
      {"Scale", &SceneBuilder::Scale},
      {"Skew", &SceneBuilder::Skew},
      {"Perspective", &SceneBuilder::Perspective},
      {"CoordinateSystem", &SceneBuilder::CoordinateSystem},
      {"CoordSysTransform", &SceneBuilder::CoordSysTransform},
      {"TransformBegin", &SceneBuilder::TransformBegin},
      {"TransformEnd", &SceneBuilder::TransformEnd},
      {"AttributeBegin", &SceneBuilder::AttributeBegin},
      {"AttributeEnd", &SceneBuilder::AttributeEnd},
      {"Color", &SceneBuilder::Color},
      {"Opacity", &SceneBuilder::Opacity},
      {"ShadingRate", &SceneBuilder::ShadingRate},
      {"ShadingInterpolation", &SceneBuilder::ShadingInterpolation},
      {"Sides", &SceneBuilder::Sides},
      {"Orientation", &SceneBuilder::Orientation},
      {"ReverseOrientation", &SceneBuilder::ReverseOrientation},
      {"Matte", &SceneBuilder::Matte},
      {"Attribute", &SceneBuilder::Attribute},
      {"LightSource", &SceneBuilder::LightSource},
      {"Illuminate", &SceneBuilder::Illuminate},
      {"Surface", &SceneBuilder::Surface},
      {"Displacement", &SceneBuilder::Displacement},
      {"Basis", &SceneBuilder::Basis},
      {"MotionBegin", &SceneBuilder::MotionBegin},
      {"MotionEnd", &SceneBuilder::MotionEnd},
      {"Sphere", &SceneBuilder::Quadric},
      {"Cone", &SceneBuilder::Quadric},
      {"Cylinder", &SceneBuilder::Quadric},
      {"Hyperboloid", &SceneBuilder::Quadric},
      {"Paraboloid", &SceneBuilder::Quadric},
      {"Disk", &SceneBuilder::Quadric},
      {"Torus", &SceneBuilder::Quadric},
      {"Polygon", &SceneBuilder::Polygon},
      {"GeneralPolygon", &SceneBuilder::GeneralPolygon},
      {"PointsPolygons", &SceneBuilder::PointsPolygons},
      {"PointsGeneralPolygons", &SceneBuilder::PointsGeneralPolygons},
      {"Patch", &SceneBuilder::Patch},
      {"PatchMesh", &SceneBuilder::PatchMesh},
      {"Procedural", &SceneBuilder::Procedural},
      {"ObjectBegin", &SceneBuilder::ObjectBegin},
      {"ObjectEnd", &SceneBuilder::ObjectEnd},
      {"ObjectInstance", &SceneBuilder::ObjectInstance},
      {"ArchiveBegin", &SceneBuilder::ArchiveBegin},
      {"ArchiveEnd", &SceneBuilder::ArchiveEnd},
      {"ReadArchive", &SceneBuilder::ReadArchive},
      // Known RenderMan requests that later work will implement: a warning, once each.
      {"DepthOfField", &SceneBuilder::DepthOfField},
      {"GeometricApproximation", &SceneBuilder::GeometricApproximation},
      {"PixelVariance", &SceneBuilder::Unsupported},
      {"Imager", &SceneBuilder::Imager},
      {"ColorSamples", &SceneBuilder::Unsupported},
      {"RelativeDetail", &SceneBuilder::RelativeDetail},
      {"ClippingPlane", &SceneBuilder::Unsupported},
      {"Camera", &SceneBuilder::Unsupported},
      {"Atmosphere", &SceneBuilder::Atmosphere},
      {"Interior", &SceneBuilder::InteriorExterior},
      {"Exterior", &SceneBuilder::InteriorExterior},
      {"AreaLightSource", &SceneBuilder::Unsupported},
      {"TextureCoordinates", &SceneBuilder::TextureCoordinates},
      {"DetailRange", &SceneBuilder::DetailRange},
      {"Detail", &SceneBuilder::Detail},
      {"SolidBegin", &SceneBuilder::SolidBegin},
      {"SolidEnd", &SceneBuilder::SolidEnd},
      {"TrimCurve", &SceneBuilder::TrimCurve},
      {"NuPatch", &SceneBuilder::NuPatch},
      {"SubdivisionMesh", &SceneBuilder::SubdivisionMesh},
      {"HierarchicalSubdivisionMesh", &SceneBuilder::HierarchicalSubdivisionMesh},
      {"Curves", &SceneBuilder::Curves},
      {"Points", &SceneBuilder::Points},
      {"Blobby", &SceneBuilder::Blobby},
      {"Geometry", &SceneBuilder::Geometry},
      {"MakeTexture", &SceneBuilder::MakeTexture},
      {"MakeShadow", &SceneBuilder::MakeShadow},
      {"MakeLatLongEnvironment", &SceneBuilder::MakeLatLongEnvironment},
      {"MakeCubeFaceEnvironment", &SceneBuilder::MakeCubeFaceEnvironment},
      {"MakeBump", &SceneBuilder::MakeBump},
      {"ScopedCoordinateSystem", &SceneBuilder::CoordinateSystem},
      {"Resource", &SceneBuilder::Unsupported},
      {"ResourceBegin", &SceneBuilder::Unsupported},
      {"ResourceEnd", &SceneBuilder::Unsupported},
      {"IfBegin", &SceneBuilder::Unsupported},
      {"IfEnd", &SceneBuilder::Unsupported},
      {"Else", &SceneBuilder::Unsupported},
      {"ElseIf", &SceneBuilder::Unsupported},
  };
  return table;
}

void SceneBuilder::record_error(const std::string& message) {
  switch (st_->policy) {
    case ErrorPolicy::Abort:
      // Returned to the caller (BuildResult::errors), which reports them.
      if (st_->errors.size() < 20) st_->errors.push_back(message);
      break;
    case ErrorPolicy::Print:
      diag_.warn(message);
      break;
    case ErrorPolicy::Ignore:
      break;
  }
}

void SceneBuilder::syntax_error(const SourceLoc& loc, const std::string& message) {
  record_error(loc.str() + ": syntax error: " + message);
}

void SceneBuilder::request(const RibRequest& req) {
  if (st_->recording) {
    bool opens = req.name == "ObjectBegin" || req.name == "ArchiveBegin";
    bool closes = req.name == "ObjectEnd" || req.name == "ArchiveEnd";
    if (closes && st_->recording_depth == 0) {
      st_->recording = nullptr;
      return;
    }
    if (opens) ++st_->recording_depth;
    if (closes) --st_->recording_depth;
    st_->recording->push_back(req);
    return;
  }
  if (st_->in_motion && req.name != "MotionEnd") {
    st_->motion_block.push_back(req);  // applied, one per time, at MotionEnd
    return;
  }
  try {
    dispatch(req);
  } catch (const SceneError& e) {
    record_error(e.what());
  } catch (const LimitError& e) {
    record_error(req.loc.str() + ": " + req.name + ": " + e.what());
  }
}

namespace {
bool is_transform_request(const std::string& n) {
  return n == "Translate" || n == "Rotate" || n == "Scale" || n == "Skew" ||
         n == "ConcatTransform" || n == "Transform" || n == "Identity" || n == "Perspective" ||
         n == "CoordSysTransform";
}
}  // namespace

void SceneBuilder::dispatch(const RibRequest& req) {
  auto& gs = st_->top();
  if (!gs.ctm_keys.empty() && is_transform_request(req.name)) {
    // A static transform under a moving one applies at every time key.
    motion_transform(std::vector<RibRequest>(gs.ctm_keys.size(), req), gs.ctm_times);
    return;
  }
  if (!gs.ctm_keys.empty() && is_geometry_request(req.name)) {
    motion_geometry(std::vector<RibRequest>(gs.ctm_keys.size(), req), gs.ctm_times, gs.ctm_keys);
    return;
  }
  invoke(req);
}

void SceneBuilder::invoke(const RibRequest& req) {
  if (culled_by_detail(req)) return;      // a representation DetailRange hides: never built
  if (skipped_by_make_task(req)) return;  // a make task needs the graphics state alone
  const auto& table = handlers();
  auto it = table.find(req.name);
  if (it == table.end()) {
    diag_.warn_once("request/" + req.name,
                    req.loc.str() + ": unknown request \"" + req.name + "\" ignored");
    return;
  }
  (this->*(it->second))(req);
}

void SceneBuilder::parse_file(const std::filesystem::path& path) {
  // A file that cannot be opened, or (as it streams) read, inflated or kept within
  // "ribbytes": an error of the ReadArchive that names it, or of the scene.
  auto read_failed = [&](const std::exception& e) {
    SourceLoc loc{path.string(), 0};
    if (!st_->file_stack.empty()) throw SceneError(loc, "ReadArchive", e.what());
    record_error(e.what());
  };
  std::unique_ptr<RibSource> source;
  try {
    source = std::make_unique<RibSource>(path.string(),
                                         static_cast<size_t>(st_->options.limits.max_rib_bytes));
  } catch (const std::exception& e) {
    read_failed(e);
    return;
  }
  // The top file as named in its folder (see scene_folder.h); archives are named already so.
  std::error_code ec;
  std::filesystem::path folder =
      std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec).parent_path(), ec);
  bool top = st_->file_stack.empty() && !ec && !path.filename().empty();
  st_->file_stack.push_back(top ? folder / path.filename() : path);
  RibTokenizer tokens(std::move(source));
  try {
    parse_rib(tokens, path.string(), *this);
  } catch (const RibReadError& e) {
    st_->file_stack.pop_back();
    read_failed(e);
    return;
  }
  st_->file_stack.pop_back();
}

void SceneBuilder::parse_text(const std::string& text, const std::string& name) {
  st_->file_stack.push_back(root_dir_ / name);
  parse_rib(text, name, *this);
  st_->file_stack.pop_back();
}

BuildResult SceneBuilder::finish() {
  if (st_->in_world) {
    const SourceLoc& loc = st_->world_begin;
    diag_.warn(loc.str() +
               ": WorldBegin: no WorldEnd before the end of the input; rendering the "
               "open frame");
    emit_frame(loc);
  }
  BuildResult out = std::move(st_->result);
  out.errors = st_->errors;
  if (!out.errors.empty()) out.frames.clear();
  return out;
}

void SceneBuilder::Ignored(const RibRequest&) {}

void SceneBuilder::Unsupported(const RibRequest& req) {
  diag_.warn_once("unsupported/" + req.name,
                  req.loc.str() + ": " + req.name + " is not supported yet; ignored");
}

void SceneBuilder::ErrorHandler(const RibRequest& req) {
  std::string h = take_string(req, 0, "handler name");
  if (h == "ignore")
    st_->policy = ErrorPolicy::Ignore;
  else if (h == "print")
    st_->policy = ErrorPolicy::Print;
  else if (h == "abort")
    st_->policy = ErrorPolicy::Abort;
  else
    throw SceneError(req.loc, req.name, "unknown handler \"" + h + "\" (abort, print, ignore)");
}

void SceneBuilder::Declare(const RibRequest& req) {
  std::string name = take_string(req, 0, "name");
  std::string decl = take_string(req, 1, "declaration");
  auto d = parse_decl(decl);
  if (!d) throw SceneError(req.loc, req.name, "cannot parse declaration \"" + decl + "\"");
  st_->decls.declare(name, *d);
}

std::vector<std::string> SceneBuilder::map_roots() const {
  if (!map_access_.confined) return {};
  std::vector<std::string> out = {root_dir_.string()};
  out.insert(out.end(), map_access_.shared.begin(), map_access_.shared.end());
  return out;
}

namespace {
// The default bucket size for this frame (Limits::bucket_w): larger when nothing in it can
// be transparent, so no bucket keeps fragments.
void choose_bucket_size(Scene& scene) {
  Limits& L = scene.options.limits;
  if (L.bucket_size_given) return;
  for (const ScenePrimitive& p : scene.primitives)
    if (p.maybe_transparent) return;
  L.bucket_w = L.bucket_h = kOpaqueBucket;
}
}  // namespace

void SceneBuilder::emit_frame(const SourceLoc& loc) {
  auto scene = std::make_shared<Scene>();
  scene->options = st_->options;
  scene->options.frame_number = st_->frame_number;
  scene->options.texture_path.push_back(root_dir_.string());  // last: the scene's own folder
  scene->options.map_roots = map_roots();
  scene->camera = Camera(scene->options);
  scene->options.depth_camera = scene->camera.depth_camera(st_->camera_from_world);
  scene->lights = st_->lights;
  scene->imager = st_->imager;
  scene->spaces.camera_from_world = st_->camera_from_world;
  scene->spaces.camera_from_named = st_->coordsys;
  scene->primitives = std::move(st_->primitives);
  choose_bucket_size(*scene);
  scene->solids = std::move(st_->solids);
  scene->source = loc.file;
  st_->primitives.clear();
  st_->lights.clear();
  st_->light_handles.clear();
  st_->result.frames.push_back(std::move(scene));
}

}  // namespace reyes
