// SceneBuilder: motion blur (MotionBegin/End around transforms and primitives, and the
// transforms that move under them), Shutter, DepthOfField and GeometricApproximation.
#include <algorithm>

#include "common/rib/request_kinds.h"
#include "common/rib/scene_builder.h"
#include "common/rib/scene_builder_state.h"

namespace reyes {

namespace {

// A moving transform at time t: entrywise linear between its keys (clamped at the ends).
Mat4 transform_at(const std::vector<Mat4>& keys, const std::vector<float>& times, float t) {
  if (keys.size() == 1 || t <= times.front()) return keys.front();
  if (t >= times.back()) return keys.back();
  size_t i = 0;
  while (i + 2 < times.size() && t > times[i + 1]) ++i;
  double f = (t - times[i]) / double(times[i + 1] - times[i]);
  return keys[i] * (1.0 - f) + keys[i + 1] * f;
}

std::vector<float> union_of(const std::vector<float>& a, const std::vector<float>& b) {
  std::vector<float> u(a);
  u.insert(u.end(), b.begin(), b.end());
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  return u;
}

bool is_relative_transform(const std::string& n) {
  return n == "Translate" || n == "Rotate" || n == "Scale" || n == "Skew" ||
         n == "ConcatTransform" || n == "Perspective";
}

}  // namespace

void SceneBuilder::MotionBegin(const RibRequest& req) {
  if (st_->in_motion) throw SceneError(req.loc, req.name, "nested MotionBegin");
  std::vector<float> times;
  for (const auto& a : req.args)
    for (double t : a.as_numbers()) times.push_back(static_cast<float>(t));
  if (times.empty()) throw SceneError(req.loc, req.name, "no times given");
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) throw SceneError(req.loc, req.name, "times must increase");
  st_->in_motion = true;
  st_->motion_times = times;
  st_->motion_block.clear();
}

void SceneBuilder::MotionEnd(const RibRequest& req) {
  if (!st_->in_motion) throw SceneError(req.loc, req.name, "without a matching MotionBegin");
  st_->in_motion = false;
  std::vector<RibRequest> block = std::move(st_->motion_block);
  std::vector<float> times = std::move(st_->motion_times);
  st_->motion_block.clear();
  if (block.empty()) return;
  if (block.size() != times.size())
    throw SceneError(block[0].loc, "MotionBegin",
                     "gives " + std::to_string(times.size()) + " times but the block holds " +
                         std::to_string(block.size()) + " requests");
  for (const auto& r : block)
    if (r.name != block[0].name)
      throw SceneError(r.loc, r.name,
                       "a motion block must repeat one request (found " + block[0].name + " and " +
                           r.name + ")");
  const std::string& name = block[0].name;
  static const std::set<std::string> transforms = {"Translate", "Rotate",          "Scale",
                                                   "Skew",      "ConcatTransform", "Transform",
                                                   "Identity",  "Perspective"};
  if (times.size() == 1) {
    dispatch(block[0]);
  } else if (transforms.count(name)) {
    motion_transform(block, times);
  } else if (name == "Blobby") {
    motion_blobby(block, times);
  } else if (is_geometry_request(name)) {
    // Deformation under a moving transform: the transform is taken at the block's times.
    const auto& gs = st_->top();
    std::vector<Mat4> ctms;
    if (!gs.ctm_keys.empty())
      for (float t : times) ctms.push_back(transform_at(gs.ctm_keys, gs.ctm_times, t));
    motion_geometry(block, times, ctms);
  } else {
    diag_.warn_once("motion/" + name, block[0].loc.str() + ": motion of " + name +
                                          " is not supported; its first time sample is used");
    dispatch(block[0]);
  }
}

void SceneBuilder::motion_transform(const std::vector<RibRequest>& reqs,
                                    const std::vector<float>& times) {
  auto& gs = st_->top();
  const size_t n = reqs.size();
  if (!gs.ctm_keys.empty() && gs.ctm_times != times) {
    // Different times: a relative transform composes at the union of both sets of times,
    // each side linear between its own keys.
    if (!is_relative_transform(reqs[0].name))
      throw SceneError(reqs[0].loc, reqs[0].name,
                       "moves at other times than the transform it replaces; use the same times");
    std::vector<Mat4> own(n);
    for (size_t k = 0; k < n; ++k) {
      gs.ctm = Mat4(1.0);
      invoke(reqs[k]);
      own[k] = gs.ctm;
    }
    std::vector<float> all = union_of(times, gs.ctm_times);
    std::vector<Mat4> keys;
    for (float t : all)
      keys.push_back(transform_at(gs.ctm_keys, gs.ctm_times, t) * transform_at(own, times, t));
    gs.ctm = keys[0];
    gs.ctm_keys = keys;
    gs.ctm_times = all;
    return;
  }
  std::vector<Mat4> keys = gs.ctm_keys.empty() ? std::vector<Mat4>(n, gs.ctm) : gs.ctm_keys;
  const Mat4 camera_from_world = st_->camera_from_world;
  const bool camera_moves = st_->camera_from_world_keys.size() == n;
  for (size_t k = 0; k < n; ++k) {
    gs.ctm = keys[k];
    if (camera_moves) st_->camera_from_world = st_->camera_from_world_keys[k];
    invoke(reqs[k]);
    keys[k] = gs.ctm;
  }
  st_->camera_from_world = camera_from_world;
  gs.ctm = keys[0];
  bool moves = false;
  for (const Mat4& m : keys) moves = moves || m != keys[0];
  gs.ctm_keys = moves ? keys : std::vector<Mat4>{};
  gs.ctm_times = moves ? times : std::vector<float>{};
}

void SceneBuilder::motion_geometry(const std::vector<RibRequest>& reqs,
                                   const std::vector<float>& times, const std::vector<Mat4>& ctms) {
  auto& gs = st_->top();
  const Mat4 keep = gs.ctm;
  const size_t n = reqs.size();
  std::vector<std::vector<std::shared_ptr<Shape>>> caps(n);
  for (size_t k = 0; k < n; ++k) {
    gs.ctm = ctms.size() == n ? ctms[k] : keep;
    st_->capture = &caps[k];
    try {
      invoke(reqs[k]);
    } catch (...) {
      st_->capture = nullptr;
      gs.ctm = keep;
      throw;
    }
  }
  st_->capture = nullptr;
  gs.ctm = keep;
  for (size_t k = 1; k < n; ++k)
    if (caps[k].size() != caps[0].size())
      throw SceneError(reqs[k].loc, reqs[k].name,
                       "the time samples of a moving primitive must have the same topology");
  // A shape with NaN or Inf at any time key is dropped at every key.
  for (size_t j = caps[0].size(); j-- > 0;) {
    bool bad = false;
    for (size_t k = 0; k < n; ++k) bad = drop_if_nonfinite(*caps[k][j], reqs[k]) || bad;
    if (bad)
      for (auto& c : caps) c.erase(c.begin() + static_cast<std::ptrdiff_t>(j));
  }
  const size_t before = st_->primitives.size();
  add_shapes(caps[0], reqs[0]);
  for (size_t j = 0; j < caps[0].size(); ++j) {
    ScenePrimitive& p = st_->primitives[before + j];
    for (size_t k = 0; k < n; ++k) {
      if (std::string(caps[k][j]->kind()) != caps[0][j]->kind())
        throw SceneError(reqs[k].loc, reqs[k].name, "time samples of different kinds of primitive");
      caps[k][j]->flip_normal = caps[0][j]->flip_normal;
      p.keys.push_back(caps[k][j]);
    }
    p.times = times;
  }
}

void SceneBuilder::Shutter(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 2, n);
  if (n[1] < n[0]) throw SceneError(req.loc, req.name, "close must not be before open");
  st_->options.shutter_open = n[0];
  st_->options.shutter_close = n[1];
}

void SceneBuilder::DepthOfField(const RibRequest& req) {
  if (req.args.empty()) {  // no arguments: back to a pinhole camera
    st_->options.fstop = 0;
    return;
  }
  std::vector<double> n;
  take_numbers(req, 0, 3, n);
  if (!(n[0] > 0 && n[1] > 0 && n[2] > 0))
    throw SceneError(req.loc, req.name, "fstop, focallength and focaldistance must be positive");
  st_->options.fstop = n[0];
  st_->options.focal_length = n[1];
  st_->options.focal_distance = n[2];
}

void SceneBuilder::GeometricApproximation(const RibRequest& req) {
  std::string type = take_string(req, 0, "approximation type");
  std::vector<double> n;
  take_numbers(req, 1, 1, n);
  if (n[0] < 0) throw SceneError(req.loc, req.name, "value must not be negative");
  if (type == "motionfactor")
    st_->mut_attrs().motion_factor = static_cast<float>(n[0]);
  else if (type == "focusfactor")
    st_->mut_attrs().focus_factor = static_cast<float>(n[0]);
  else
    diag_.warn_once("geomapprox/" + type, req.loc.str() + ": GeometricApproximation \"" + type +
                                              "\" is not supported; ignored");
}

}  // namespace reyes
