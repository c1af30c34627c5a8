#pragma once
// Cubic Bezier helpers: Bernstein weights, restriction to a sub-interval.
#include <array>

namespace reyes {

inline void bernstein3(double t, double w[4]) {
  double s = 1.0 - t;
  w[0] = s * s * s;
  w[1] = 3.0 * t * s * s;
  w[2] = 3.0 * t * t * s;
  w[3] = t * t * t;
}

inline void bernstein3_deriv(double t, double w[4]) {
  double s = 1.0 - t;
  w[0] = -3.0 * s * s;
  w[1] = 3.0 * s * s - 6.0 * t * s;
  w[2] = 6.0 * t * s - 3.0 * t * t;
  w[3] = 3.0 * t * t;
}

// Control points of the same cubic restricted to [t0, t1] (blossoming).
template <class T>
std::array<T, 4> cubic_subrange(const std::array<T, 4>& p, double t0, double t1) {
  auto blossom = [&](double a, double b, double c) {
    T q0 = p[0] * (1 - a) + p[1] * a, q1 = p[1] * (1 - a) + p[2] * a,
      q2 = p[2] * (1 - a) + p[3] * a;
    T r0 = q0 * (1 - b) + q1 * b, r1 = q1 * (1 - b) + q2 * b;
    return r0 * (1 - c) + r1 * c;
  };
  return {blossom(t0, t0, t0), blossom(t0, t0, t1), blossom(t0, t1, t1), blossom(t1, t1, t1)};
}

}  // namespace reyes
