#pragma once
// The seven RenderMan quadrics with their sweep parameters.
#include "common/geometry/shape.h"

namespace reyes {

enum class QuadricKind { Sphere, Cone, Cylinder, Hyperboloid, Paraboloid, Disk, Torus };

struct QuadricParams {
  QuadricKind kind = QuadricKind::Sphere;
  // Meaning per kind (RISpec 5.3):
  //  Sphere: a=radius b=zmin c=zmax          Cone: a=height b=radius
  //  Cylinder: a=radius b=zmin c=zmax        Paraboloid: a=rmax b=zmin c=zmax
  //  Disk: a=height b=radius                 Torus: a=major b=minor c=phimin d=phimax (degrees)
  //  Hyperboloid: p1, p2
  double a = 1, b = 0, c = 0, d = 0;
  DVec3 p1{0}, p2{0};
  double thetamax = 360.0;  // degrees
};

class QuadricShape : public Shape {
 public:
  QuadricShape(const QuadricParams& q, const Mat4& camera_from_object);
  const char* kind() const override;
  Box3 bound(const ParamRange& r) const override;
  int min_dice() const override { return 8; }
  void eval(const ParamRange& r, int nu, int nv, SurfaceSamples& out) const override;

 private:
  struct Angle {
    double c, s;  // cosine and sine
  };
  Angle sweep(double u) const;  // theta at u
  Angle phi(double v) const;    // the sphere's latitude or the torus's tube angle at v
  // Object-space point and derivatives at (u, v), given their angles.
  void eval_object(Angle theta, double v, Angle phi, DVec3& P, DVec3& dPdu, DVec3& dPdv) const;

  QuadricParams q_;
  Mat4 camera_from_object_;
  double theta_max_rad_;
  double phi_min_ = 0, phi_max_ = 0;  // sphere and torus
};

}  // namespace reyes
