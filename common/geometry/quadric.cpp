#include "common/geometry/quadric.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace reyes {

QuadricShape::QuadricShape(const QuadricParams& q, const Mat4& camera_from_object)
    : q_(q), camera_from_object_(camera_from_object), theta_max_rad_(radians(q.thetamax)) {
  if (q.kind == QuadricKind::Sphere) {
    double r = std::abs(q.a);
    double zmin = std::clamp(std::min(q.b, q.c), -r, r),
           zmax = std::clamp(std::max(q.b, q.c), -r, r);
    phi_min_ = r > 0 ? std::asin(zmin / r) : 0.0;
    phi_max_ = r > 0 ? std::asin(zmax / r) : 0.0;
  } else if (q.kind == QuadricKind::Torus) {
    phi_min_ = radians(q.c);
    phi_max_ = radians(q.d);
  }
}

const char* QuadricShape::kind() const {
  switch (q_.kind) {
    case QuadricKind::Sphere:
      return "Sphere";
    case QuadricKind::Cone:
      return "Cone";
    case QuadricKind::Cylinder:
      return "Cylinder";
    case QuadricKind::Hyperboloid:
      return "Hyperboloid";
    case QuadricKind::Paraboloid:
      return "Paraboloid";
    case QuadricKind::Disk:
      return "Disk";
    case QuadricKind::Torus:
      return "Torus";
  }
  return "Quadric";
}

QuadricShape::Angle QuadricShape::sweep(double u) const {
  const double th = u * theta_max_rad_;
  return Angle{std::cos(th), std::sin(th)};
}

QuadricShape::Angle QuadricShape::phi(double v) const {
  if (q_.kind != QuadricKind::Sphere && q_.kind != QuadricKind::Torus) return Angle{1.0, 0.0};
  const double p = phi_min_ + v * (phi_max_ - phi_min_);
  return Angle{std::cos(p), std::sin(p)};
}

void QuadricShape::eval_object(Angle theta, double v, Angle ph, DVec3& P, DVec3& dPdu,
                               DVec3& dPdv) const {
  const double ct = theta.c, st = theta.s, cp = ph.c, sp = ph.s;
  const double tm = theta_max_rad_;
  switch (q_.kind) {
    case QuadricKind::Sphere: {
      double r = q_.a, dphi = phi_max_ - phi_min_;
      P = DVec3(r * ct * cp, r * st * cp, r * sp);
      dPdu = DVec3(-r * st * cp * tm, r * ct * cp * tm, 0.0);
      dPdv = DVec3(-r * ct * sp * dphi, -r * st * sp * dphi, r * cp * dphi);
      break;
    }
    case QuadricKind::Cone: {
      double h = q_.a, r = q_.b * (1 - v);
      P = DVec3(r * ct, r * st, v * h);
      dPdu = DVec3(-r * st * tm, r * ct * tm, 0.0);
      dPdv = DVec3(-q_.b * ct, -q_.b * st, h);
      break;
    }
    case QuadricKind::Cylinder: {
      double r = q_.a, z = q_.b + v * (q_.c - q_.b);
      P = DVec3(r * ct, r * st, z);
      dPdu = DVec3(-r * st * tm, r * ct * tm, 0.0);
      dPdv = DVec3(0.0, 0.0, q_.c - q_.b);
      break;
    }
    case QuadricKind::Hyperboloid: {
      DVec3 l = q_.p1 + v * (q_.p2 - q_.p1), dl = q_.p2 - q_.p1;
      P = DVec3(l.x * ct - l.y * st, l.x * st + l.y * ct, l.z);
      dPdu = DVec3((-l.x * st - l.y * ct) * tm, (l.x * ct - l.y * st) * tm, 0.0);
      dPdv = DVec3(dl.x * ct - dl.y * st, dl.x * st + dl.y * ct, dl.z);
      break;
    }
    case QuadricKind::Paraboloid: {
      double rmax = q_.a, zmin = q_.b, zmax = q_.c, z = zmin + v * (zmax - zmin);
      double ratio = zmax != 0.0 ? std::max(z / zmax, 0.0) : 0.0;
      double r = rmax * std::sqrt(ratio);
      // dr/dv = rmax / (2 sqrt(z zmax)) * (zmax - zmin); infinite at the apex, clamp.
      double drdv =
          (r > 1e-12 && zmax != 0.0) ? rmax * rmax * (zmax - zmin) / (2.0 * zmax * r) : 0.0;
      P = DVec3(r * ct, r * st, z);
      dPdu = DVec3(-r * st * tm, r * ct * tm, 0.0);
      dPdv = DVec3(drdv * ct, drdv * st, zmax - zmin);
      break;
    }
    case QuadricKind::Disk: {
      double r = q_.b * (1 - v);
      P = DVec3(r * ct, r * st, q_.a);
      dPdu = DVec3(-r * st * tm, r * ct * tm, 0.0);
      dPdv = DVec3(-q_.b * ct, -q_.b * st, 0.0);
      break;
    }
    case QuadricKind::Torus: {
      double R = q_.a, rm = q_.b, dphi = phi_max_ - phi_min_, rr = R + rm * cp;
      P = DVec3(rr * ct, rr * st, rm * sp);
      dPdu = DVec3(-rr * st * tm, rr * ct * tm, 0.0);
      dPdv = DVec3(-rm * sp * dphi * ct, -rm * sp * dphi * st, rm * cp * dphi);
      break;
    }
  }
}

void QuadricShape::eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const {
  const int n = (nu + 1) * (nv + 1);
  out.P.resize(n);
  out.dPdu.resize(n);
  out.dPdv.resize(n);
  // The sweep's cosine and sine per column and the sphere's or torus's per row, once each.
  std::vector<Angle> theta(static_cast<size_t>(nu) + 1);
  for (int i = 0; i <= nu; ++i) theta[i] = sweep(r.u_at(i, nu));
  for (int j = 0; j <= nv; ++j) {
    const double v = r.v_at(j, nv);
    const Angle ph = phi(v);
    for (int i = 0; i <= nu; ++i) {
      DVec3 P, du, dv;
      eval_object(theta[i], v, ph, P, du, dv);
      int k = j * (nu + 1) + i;
      out.P[k] = Vec3(transform_point(camera_from_object_, P));
      out.dPdu[k] = Vec3(transform_vector(camera_from_object_, du));
      out.dPdv[k] = Vec3(transform_vector(camera_from_object_, dv));
    }
  }
}

Box3 QuadricShape::bound(const ParamRange& r) const { return sampled_bound(*this, r, 8); }

}  // namespace reyes
