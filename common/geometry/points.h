#pragma once
// RiPoints: disks of diameter "width" ("constantwidth", default 1) centred at P. One
// PointsShape holds every point of a request, an ItemBatch (geometry/item_batch) of one quad
// per point, so millions cost no grid or shape each. Each disk is cut from its quad per sample
// by keeps_point (keep value 2), in the quad's unit square (u, v), which shaders see too.
// Without "N" a disk faces the camera: its quad lies in the plane of constant depth through P,
// so it projects to a square and the disk to a circle, under perspective too, with no depth
// extent to bound. With "N" (as PRMan does) each disk lies in the plane through P
// perpendicular to its N, facing along it (so Sides 1 culls the disks that face away); a
// zero N leaves that disk facing the camera. N also reaches shaders.
#include <memory>
#include <string>
#include <vector>

#include "common/geometry/item_batch.h"

namespace reyes {

class PointsShape : public ItemBatch {
 public:
  // Camera-space centres and radii, in the order of the splits (batch_split_order), and
  // each disk's unit normal (camera space), or none: all face the camera.
  PointsShape(std::vector<Vec3> P, std::vector<float> radius, std::vector<Vec3> normal = {});
  const char* kind() const override { return "Points"; }
  void eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const override;
  // Inside the disk inscribed in a point's unit square.
  bool keeps_point(double u, double v) const override;
  // Per-point variables (every class but constant): one value for all four corners.
  bool own_var(size_t index, const ParamRange& r, int nu, int nv, float* out) const override;

 protected:
  Box3 item_box(size_t k) const override;
  uint8_t item_keep(size_t k) const override { return radius_[k] > 0.0f ? 2 : 0; }

 private:
  // The disk's two axes (each of its radius' length; zero: it faces the camera).
  void axes(size_t k, Vec3& a, Vec3& b) const;

  std::vector<Vec3> P_;
  std::vector<float> radius_;
  std::vector<Vec3> normal_;  // empty: every disk faces the camera
};

// The shape of a Points request, or null when it has no points. Per-point variables are
// stored one item per point, reordered like the points; "width" and "constantwidth" are
// object-space lengths. With `reorder` false the input order is kept: a moving primitive's
// time keys are built one request at a time, and deforming points could sort differently at
// each, pairing the wrong points (the cost: pieces of an incoherent order span much of the
// screen, so buckets visit more of them).
std::shared_ptr<PointsShape> build_points(const ParamList& params, const Mat4& camera_from_object,
                                          bool reorder, const SourceLoc& loc,
                                          const std::string& request);

}  // namespace reyes
