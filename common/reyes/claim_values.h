#pragma once
// What a micropolygon's triangles give the samples they claim (claim_scan.h), several claims
// at a time in SIMD (Highway, dynamic dispatch): each sample's barycentrics from the exact
// double edge functions, its depth, and its colour and opacity interpolated from the
// triangle's vertices. Every lane does exactly the arithmetic of the scalar hider, in the
// same order and without fused multiply-adds (-ffp-contract=off), so every target gives the
// same bits: l2 = float(E01 * inv01), l0 = float(E12 * inv12), l1 = 1 - l0 - l2,
// z = l0 za + l1 zb + l2 zc, and a colour is vertex a's exactly where all three are equal.
#include <cstddef>
#include <cstdint>

#include "common/reyes/claim_scan.h"

namespace reyes::raster {

// One triangle's constants: its canonical edges E01 and E12 (ax, ay, dx, dy; raster_triangle.h)
// and the reciprocals of their values at the opposite vertices; where its vertices' raster
// positions (x, y, z), colours and opacities (r, g, b) are (vertex a, b, c).
struct TriangleValues {
  double e01[4], e12[4];
  double inv01, inv12;
  const float *P[3], *C[3], *O[3];
  bool same_C, same_O;  // the three vertices' values are equal: the sample's is a's, exactly
};

// The values of `count` claims, one array entry each (arrays of count rounded up to the
// widest vector, 16 floats, may be written past count).
struct ClaimValueArrays {
  float *l0, *l1, *l2, *z;
  float *C[3], *O[3];
};

// For claims[h] (h < count) of the samples at x[index[h]], y[index[h]]: first[h] says whether
// t1 (else t2) claims it. `colours`, `opacities`: interpolate C, O too (else not written).
// index and first must be readable up to count rounded up to 16 (the tail is read, unused).
void claim_values(const TriangleValues& t1, const TriangleValues& t2, const float* x,
                  const float* y, const ClaimList& claims, size_t count, bool colours,
                  bool opacities, const ClaimValueArrays& out);

}  // namespace reyes::raster
