#pragma once
// The RIB target that builds Scenes: it keeps the graphics state (options, attribute and
// transform stacks, lights, objects, archives) and emits one immutable Scene per frame.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/core/diagnostics.h"
#include "common/rib/params.h"
#include "common/rib/rib_request.h"
#include "common/scene/scene.h"

namespace reyes {

class ShaderLibrary;
namespace sl {
class CompileCache;
}
class SurfaceShader;
struct ShaderInstance;

enum class ErrorPolicy { Abort, Print, Ignore };

// A Make* request that reads an earlier frame's Display (a multi-pass scene: a shadow map
// made from a depth pass). It can run only once that frame is rendered, so a local render
// records it to run between frames and the coordinator's analysis learns from it which
// frames wait for which.
struct PassMake {
  std::string request;  // "MakeShadow", ...
  SourceLoc loc;
  int after_frames = 0;  // runs once frames [0, after_frames) are rendered
  std::vector<std::pair<int, std::string>> inputs;  // (frame index, Display name) it reads
  std::string output;                               // the file it makes
  // Makes the file from the inputs' paths, in order; "" or an error. Set for local renders.
  std::function<std::string(const std::vector<std::string>&)> run;
};

// Where a farm bundle carries the image of frame `frame`'s Display `display` for the frames
// after it (".passes/<frame>/<display>"): passes that reuse a Display name stay apart, and no
// file of the scene's own is replaced.
std::string pass_bundle_path(int frame, const std::string& display);

// Every Make* request of the scene in the order read, whatever MakeFiles says: on the farm
// each is a task run once for the whole job (coordinator/make_graph), and a worker runs one
// by its index (MakeFiles::Task).
struct MakeRequest {
  std::string request;  // "MakeTexture", ...
  SourceLoc loc;
  int after_frames = 0;             // frames [0, after_frames) are read before it
  std::vector<std::string> inputs;  // the files it reads, as the scene names them
  std::vector<std::pair<int, std::string>> pass_inputs;  // or the earlier Displays it reads
  std::string output;                                    // the file it makes, as named
};

struct BuildResult {
  std::vector<std::shared_ptr<const Scene>> frames;
  std::vector<PassMake> pass_makes;
  std::vector<MakeRequest> makes;
  std::vector<std::string> errors;  // "file:line: Request: message"
  bool ok() const { return errors.empty(); }
};

// What Make* requests (MakeTexture, MakeShadow, ...) do while the RIB is read.
enum class MakeFiles {
  Skip,   // nothing is written: the coordinator's analysis, and a worker rendering buckets
          // (the coordinator delivers what make tasks made in the bundle)
  Write,  // a local render: each output goes where the scene names it
  Task,   // a farm make task: only the Make* request of index `task` runs, its output
          // inside the job's bundle folder; no primitive is built
};

// Which files a scene may read as maps (texture(), shadow(), ...) and Make* inputs.
struct MapAccess {
  // A farm job, unpacked in a folder of its own on a machine that is not the user's: only
  // files inside that folder or `shared` are read, never the machine's other files.
  bool confined = false;
  std::vector<std::string> shared;  // folders every worker mounts at the same path
};

class SceneBuilder : public RibTarget {
 public:
  // Paths in the scene (ReadArchive) must resolve inside `root_dir`.
  // `shaders`: the compiled-shader cache to share (null: one of this builder's own).
  SceneBuilder(std::filesystem::path root_dir, Diagnostics& diag,
               std::shared_ptr<sl::CompileCache> shaders = nullptr);
  ~SceneBuilder() override;

  void request(const RibRequest& req) override;
  void syntax_error(const SourceLoc& loc, const std::string& message) override;

  // `task`: with MakeFiles::Task, the index (in BuildResult::makes) of the request to run.
  void set_make_files(MakeFiles m, int task = -1) {
    make_files_ = m;
    make_task_ = task;
  }
  void set_map_access(MapAccess a) { map_access_ = std::move(a); }

  // Reads and parses one RIB file (also used for ReadArchive).
  void parse_file(const std::filesystem::path& path);
  // Parses RIB text as if read from a file named `name` in the root folder.
  void parse_text(const std::string& text, const std::string& name);
  // Ends the input: emits a frame left open and returns everything built.
  BuildResult finish();

 private:
  struct State;
  using Handler = void (SceneBuilder::*)(const RibRequest&);
  static const std::map<std::string, Handler>& handlers();
  void dispatch(const RibRequest& req);
  void invoke(const RibRequest& req);  // the handler alone, no motion handling
  // Runs `reqs[k]` with the transform of time key k, capturing shapes; adds moving primitives.
  void motion_geometry(const std::vector<RibRequest>& reqs, const std::vector<float>& times,
                       const std::vector<Mat4>& ctms);
  void motion_transform(const std::vector<RibRequest>& reqs, const std::vector<float>& times);
  // A Blobby, or the time samples of a moving one (the requests of a motion block at `times`,
  // with the same code): polygonized once, at the first, and that mesh moved onto each
  // sample's surface (or carried by a moving transform).
  void motion_blobby(const std::vector<RibRequest>& reqs, const std::vector<float>& times);
  void record_error(const std::string& message);
  // `v` held to [lo, hi]; outside, it is clamped with a warning naming `what` and where.
  double clamp_with_warning(const RibRequest& req, const std::string& what, double v, double lo,
                            double hi);

  // Options, camera and frames.
  void Format(const RibRequest&);
  void FrameAspectRatio(const RibRequest&);
  void ScreenWindow(const RibRequest&);
  void CropWindow(const RibRequest&);
  void Projection(const RibRequest&);
  void Clipping(const RibRequest&);
  void PixelSamples(const RibRequest&);
  void PixelFilter(const RibRequest&);
  void Exposure(const RibRequest&);
  void Quantize(const RibRequest&);
  void Display(const RibRequest&);
  void framebuffer_display(DisplaySpec d, const RibRequest& req);
  bool aov_display(DisplaySpec& d, const RibRequest& req);
  void Hider(const RibRequest&);
  void Option(const RibRequest&);
  void FrameBegin(const RibRequest&);
  void FrameEnd(const RibRequest&);
  void WorldBegin(const RibRequest&);
  void WorldEnd(const RibRequest&);
  void ErrorHandler(const RibRequest&);
  void Declare(const RibRequest&);
  void Ignored(const RibRequest&);
  void Unsupported(const RibRequest&);
  // Transforms.
  void Identity(const RibRequest&);
  void Transform(const RibRequest&);
  void ConcatTransform(const RibRequest&);
  void Translate(const RibRequest&);
  void Rotate(const RibRequest&);
  void Scale(const RibRequest&);
  void Skew(const RibRequest&);
  void Perspective(const RibRequest&);
  void CoordinateSystem(const RibRequest&);
  void CoordSysTransform(const RibRequest&);
  void TransformBegin(const RibRequest&);
  void TransformEnd(const RibRequest&);
  // Attributes.
  void AttributeBegin(const RibRequest&);
  void SolidBegin(const RibRequest&);
  void SolidEnd(const RibRequest&);
  void AttributeEnd(const RibRequest&);
  void Color(const RibRequest&);
  void Opacity(const RibRequest&);
  void ShadingRate(const RibRequest&);
  void ShadingInterpolation(const RibRequest&);
  void TextureCoordinates(const RibRequest&);
  void Sides(const RibRequest&);
  void Orientation(const RibRequest&);
  void ReverseOrientation(const RibRequest&);
  void Matte(const RibRequest&);
  void Attribute(const RibRequest&);
  void LightSource(const RibRequest&);
  void Illuminate(const RibRequest&);
  void Surface(const RibRequest&);
  void Displacement(const RibRequest&);
  void Atmosphere(const RibRequest&);
  void InteriorExterior(const RibRequest&);
  void Imager(const RibRequest&);
  void Basis(const RibRequest&);
  void MotionBegin(const RibRequest&);
  void MotionEnd(const RibRequest&);
  void Shutter(const RibRequest&);
  void DepthOfField(const RibRequest&);
  void GeometricApproximation(const RibRequest&);
  // Level of detail (builder_detail.cpp).
  void Detail(const RibRequest&);
  void DetailRange(const RibRequest&);
  void RelativeDetail(const RibRequest&);
  // True for a request that makes primitives while the current representation's detail
  // range hides it: it is skipped before anything is built.
  bool culled_by_detail(const RibRequest& req) const;
  // Geometry (builder_geometry.cpp).
  void Quadric(const RibRequest&);
  void Polygon(const RibRequest&);
  void GeneralPolygon(const RibRequest&);
  void PointsPolygons(const RibRequest&);
  void PointsGeneralPolygons(const RibRequest&);
  void Patch(const RibRequest&);
  void PatchMesh(const RibRequest&);
  void Procedural(const RibRequest&);
  void Geometry(const RibRequest&);  // builder_builtin_geometry.cpp
  // NURBS (builder_nurbs.cpp).
  void NuPatch(const RibRequest&);
  void TrimCurve(const RibRequest&);
  // Curves (builder_curves.cpp).
  void Curves(const RibRequest&);
  // Points (builder_points.cpp) and Blobby (builder_blobby.cpp).
  void Points(const RibRequest&);
  void Blobby(const RibRequest&);
  // Subdivision surfaces (builder_subdiv.cpp).
  void SubdivisionMesh(const RibRequest&);
  void HierarchicalSubdivisionMesh(const RibRequest&);
  void subdiv_mesh(const RibRequest& req, int counts_per_tag);
  // Objects and archives.
  void ObjectBegin(const RibRequest&);
  void ObjectEnd(const RibRequest&);
  void ObjectInstance(const RibRequest&);
  void ArchiveBegin(const RibRequest&);
  void ArchiveEnd(const RibRequest&);
  void ReadArchive(const RibRequest&);
  // Texture files (builder_textures.cpp).
  void MakeTexture(const RibRequest&);
  void MakeBump(const RibRequest&);
  void MakeLatLongEnvironment(const RibRequest&);
  void MakeCubeFaceEnvironment(const RibRequest&);
  void MakeShadow(const RibRequest&);
  // The input file of a Make* request (texture search path, then the scene's folder), or
  // empty when the request is to be skipped (MakeFiles::Skip, or a warning says why); its output
  // path (relative names from the scene's folder).
  std::string make_input(const std::string& name, const RibRequest& req);
  using PassRun = std::function<std::string(const std::vector<std::string>&)>;
  // The request as BuildResult::makes lists it: which earlier frames' Displays it reads.
  MakeRequest make_request(const RibRequest& req, const std::vector<std::string>& inputs,
                           const std::string& output) const;
  // A request that reads earlier frames' Displays: recorded (a local render and the
  // analysis) or run now on the images the coordinator delivered (a make task).
  void pass_make(const RibRequest& req, const MakeRequest& m, const std::string& dest,
                 const PassRun& run);
  // `output` as the scene names it, `dest` where it is written.
  void run_make(const RibRequest& req, const std::vector<std::string>& inputs,
                const std::string& output, const std::string& dest, const PassRun& run);
  // True for a request that only makes primitives, which a make task does not build.
  bool skipped_by_make_task(const RibRequest& req) const;
  std::string make_output(const std::string& name, const RibRequest& req) const;

  void add_shapes(const std::vector<std::shared_ptr<Shape>>& shapes, const RibRequest& req);
  // Warns (naming file:line and the variable) and returns true for a shape with NaN or Inf.
  bool drop_if_nonfinite(const Shape& s, const RibRequest& req);
  void emit_frame(const SourceLoc& loc);
  // Shaders (builder_shaders.cpp): the shading-language shader `name` of type `kind` bound
  // to `params`, or null when no NAME.sl is on the search path. A source that does not
  // compile, or is of another type, is an error.
  std::shared_ptr<const ShaderInstance> find_shader(const std::string& name, int kind,
                                                    const ParamList& params, const RibRequest& req);
  std::vector<std::filesystem::path> shader_dirs() const;
  void set_search_path(const ParamList& p, const RibRequest& req);
  std::shared_ptr<const SurfaceShader> default_surface();

  std::unique_ptr<State> st_;
  std::filesystem::path root_dir_;
  Diagnostics& diag_;
  std::unique_ptr<ShaderLibrary> shaders_;
  MakeFiles make_files_ = MakeFiles::Skip;
  int make_task_ = -1;
  MapAccess map_access_;
  // MapAccess as folders (the scene's own first); empty when not confined.
  std::vector<std::string> map_roots() const;
};

}  // namespace reyes
