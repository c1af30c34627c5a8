#include "common/geometry/bicubic_patch.h"

#include "common/geometry/bezier.h"

namespace reyes {

Box3 BicubicPatch::bound(const ParamRange& r) const {
  std::array<DVec3, 16> rows;
  for (int a = 0; a < 4; ++a) {
    auto sub = cubic_subrange<DVec3>({cp_[a * 4], cp_[a * 4 + 1], cp_[a * 4 + 2], cp_[a * 4 + 3]},
                                     r.u0, r.u1);
    for (int b = 0; b < 4; ++b) rows[a * 4 + b] = sub[b];
  }
  Box3 box;
  for (int b = 0; b < 4; ++b) {
    auto sub = cubic_subrange<DVec3>({rows[b], rows[4 + b], rows[8 + b], rows[12 + b]}, r.v0, r.v1);
    for (const DVec3& p : sub) box.extend(p);
  }
  double mag = std::max(glm::length(box.lo), glm::length(box.hi));
  box.pad(1e-6 * mag);
  return box;
}

void BicubicPatch::eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const {
  const int n = (nu + 1) * (nv + 1);
  out.P.resize(n);
  out.dPdu.resize(n);
  out.dPdv.resize(n);
  std::vector<std::array<double, 4>> bu(nu + 1), du(nu + 1);
  for (int i = 0; i <= nu; ++i) {
    bernstein3(r.u_at(i, nu), bu[i].data());
    bernstein3_deriv(r.u_at(i, nu), du[i].data());
  }
  for (int j = 0; j <= nv; ++j) {
    double bv[4], dv[4];
    bernstein3(r.v_at(j, nv), bv);
    bernstein3_deriv(r.v_at(j, nv), dv);
    // Collapse v first: four curves in u for P and for dP/dv.
    DVec3 row[4], drow[4];
    for (int b = 0; b < 4; ++b) {
      row[b] = drow[b] = DVec3(0.0);
      for (int a = 0; a < 4; ++a) {
        row[b] += bv[a] * cp_[a * 4 + b];
        drow[b] += dv[a] * cp_[a * 4 + b];
      }
    }
    for (int i = 0; i <= nu; ++i) {
      DVec3 P(0.0), Pu(0.0), Pv(0.0);
      for (int b = 0; b < 4; ++b) {
        P += bu[i][b] * row[b];
        Pu += du[i][b] * row[b];
        Pv += bu[i][b] * drow[b];
      }
      int k = j * (nu + 1) + i;
      out.P[k] = Vec3(P);
      out.dPdu[k] = Vec3(Pu);
      out.dPdv[k] = Vec3(Pv);
    }
  }
}

}  // namespace reyes
