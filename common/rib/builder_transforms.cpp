// SceneBuilder: the transform stack. Transforms compose in double precision as
// camera_from_object = camera_from_object * M (RIB's row-vector order, see math.h).
#include <glm/gtc/matrix_transform.hpp>

#include "common/rib/scene_builder.h"
#include "common/rib/scene_builder_state.h"

namespace reyes {

namespace {
Mat4 matrix_from(const std::vector<double>& n) {
  Mat4 m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = n[c * 4 + r];
  return m;
}
}  // namespace

void SceneBuilder::Identity(const RibRequest&) {
  st_->top().ctm = st_->in_world ? st_->camera_from_world : Mat4(1.0);
}

void SceneBuilder::Transform(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 16, n);
  // Inside the world block the matrix is object-to-world (as PRMan and Aqsis read it).
  st_->top().ctm = (st_->in_world ? st_->camera_from_world : Mat4(1.0)) * matrix_from(n);
}

void SceneBuilder::ConcatTransform(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 16, n);
  st_->top().ctm = st_->top().ctm * matrix_from(n);
}

void SceneBuilder::Translate(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 3, n);
  st_->top().ctm = glm::translate(st_->top().ctm, DVec3(n[0], n[1], n[2]));
}

void SceneBuilder::Rotate(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 4, n);
  DVec3 axis(n[1], n[2], n[3]);
  if (glm::length(axis) == 0.0) throw SceneError(req.loc, req.name, "zero rotation axis");
  st_->top().ctm = glm::rotate(st_->top().ctm, radians(n[0]), glm::normalize(axis));
}

void SceneBuilder::Scale(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 3, n);
  st_->top().ctm = glm::scale(st_->top().ctm, DVec3(n[0], n[1], n[2]));
}

void SceneBuilder::Skew(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 7, n);
  // RISpec Skew: shear so that vector a moves toward b by angle (after Pixar's definition).
  DVec3 a = glm::normalize(DVec3(n[1], n[2], n[3]));
  DVec3 b = DVec3(n[4], n[5], n[6]);
  DVec3 b_perp = b - glm::dot(b, a) * a;
  if (glm::length(b_perp) == 0.0) return;
  b_perp = glm::normalize(b_perp);
  double ab = glm::dot(glm::normalize(b), a);
  double ang = std::acos(std::clamp(ab, -1.0, 1.0));
  double target = ang - radians(n[0]);
  if (target <= 0.0 || target >= kPi) throw SceneError(req.loc, req.name, "skew angle too large");
  double d = std::cos(target) / std::sin(target) - std::cos(ang) / std::sin(ang);
  d = -d;
  // M = I + d * b_perp (x) a : moves points along a in proportion to their b_perp component.
  Mat4 m(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c][r] += d * a[r] * b_perp[c];
  st_->top().ctm = st_->top().ctm * m;
}

void SceneBuilder::Perspective(const RibRequest& req) {
  std::vector<double> n;
  take_numbers(req, 0, 1, n);
  if (!(n[0] > 0 && n[0] < 180)) throw SceneError(req.loc, req.name, "fov must be in (0, 180)");
  double f = 1.0 / std::tan(radians(n[0]) * 0.5);
  Mat4 m(0.0);
  m[0][0] = f;
  m[1][1] = f;
  m[2][2] = 1.0;
  m[2][3] = 1.0;  // w = z
  st_->top().ctm = st_->top().ctm * m;
}

void SceneBuilder::CoordinateSystem(const RibRequest& req) {
  st_->coordsys[take_string(req, 0, "coordinate system name")] = st_->top().ctm;
}

void SceneBuilder::CoordSysTransform(const RibRequest& req) {
  std::string name = take_string(req, 0, "coordinate system name");
  auto it = st_->coordsys.find(name);
  if (it == st_->coordsys.end())
    throw SceneError(req.loc, req.name, "unknown coordinate system \"" + name + "\"");
  st_->top().ctm = it->second;
}

void SceneBuilder::TransformBegin(const RibRequest&) {
  st_->blocks.push_back(State::Block::Transform);
  st_->stack.push_back(st_->top());
}

void SceneBuilder::TransformEnd(const RibRequest& req) {
  if (st_->blocks.empty() || st_->blocks.back() != State::Block::Transform)
    throw SceneError(req.loc, req.name, "without a matching TransformBegin");
  st_->blocks.pop_back();
  auto attrs = st_->stack.back().attrs;  // attributes survive TransformEnd
  st_->stack.pop_back();
  st_->top().attrs = attrs;
}

}  // namespace reyes
