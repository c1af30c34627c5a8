#include "common/geometry/bilinear_patch.h"

namespace reyes {

DVec3 BilinearPatch::point(double u, double v) const {
  return (1 - u) * (1 - v) * corners_[0] + u * (1 - v) * corners_[1] + (1 - u) * v * corners_[2] +
         u * v * corners_[3];
}

Box3 BilinearPatch::bound(const ParamRange& r) const {
  // A bilinear patch lies in the convex hull of its corners, for any sub-range too.
  Box3 b;
  b.extend(point(r.u0, r.v0));
  b.extend(point(r.u1, r.v0));
  b.extend(point(r.u0, r.v1));
  b.extend(point(r.u1, r.v1));
  double mag = std::max(glm::length(b.lo), glm::length(b.hi));
  b.pad(4e-7 * mag);  // float rounding of diced points
  return b;
}

void BilinearPatch::eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const {
  const int n = (nu + 1) * (nv + 1);
  out.P.resize(n);
  out.dPdu.resize(n);
  out.dPdv.resize(n);
  for (int j = 0; j <= nv; ++j) {
    double v = r.v_at(j, nv);
    for (int i = 0; i <= nu; ++i) {
      double u = r.u_at(i, nu);
      int k = j * (nu + 1) + i;
      out.P[k] = Vec3(point(u, v));
      out.dPdu[k] = Vec3((1 - v) * (corners_[1] - corners_[0]) + v * (corners_[3] - corners_[2]));
      out.dPdv[k] = Vec3((1 - u) * (corners_[2] - corners_[0]) + u * (corners_[3] - corners_[1]));
    }
  }
}

}  // namespace reyes
