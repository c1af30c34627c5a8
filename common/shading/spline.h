#pragma once
// The Shading Language's spline(): spline([basis,] value, k0, k1, ..., kn) and its array
// form, over whole grids, one float channel at a time (a colour or point spline is three
// calls). As in the RISpec, PRMan, Aqsis and OSL, value is clamped to [0,1] and the knots
// are read as a uniform cubic spline: windows of 4 knots, advanced by the basis's step,
// give (nknots - 4) / step + 1 segments spread evenly over [0,1]:
//   "catmull-rom" (default; "catmullrom")  step 1; passes through k1 .. k(n-2)
//   "bspline" ("b-spline")                  step 1; approximates the knots
//   "bezier"                                step 3; 3m+1 knots, passes through k0, k3, ...
//   "hermite"                               step 2; knots are value, tangent pairs
//   "linear"                                step 1; piecewise linear through k1 .. k(n-2):
//                                           the first and last knots are ignored, as for
//                                           catmull-rom (Aqsis's and OSL's basis tables)
// Every basis needs at least 4 knots; with fewer the result is knots[0] (0 if none), and
// a count that does not fit the step uses the whole segments it holds.
#include <cstddef>
#include <string_view>

namespace reyes::shadeops {

enum class SplineBasis { CatmullRom, Bezier, BSpline, Hermite, Linear };

bool parse_spline_basis(std::string_view name, SplineBasis& out);  // case-insensitive
int spline_min_knots(SplineBasis);                                 // for error messages

// knots[k][i]: knot k at point i (k < nknots); channels 1 or 3 handled by calling per channel.
void spline(SplineBasis b, const float* value, const float* const* knots, int nknots, size_t n,
            float* out);
float spline_at(SplineBasis b, float value, const float* knots, int nknots);

}  // namespace reyes::shadeops
