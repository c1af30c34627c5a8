#pragma once
// The hider's edge tests over a run of a pixel's samples, vectorized with Highway (dynamic
// dispatch: the widest of SSE2..AVX-512 the CPU has). A micropolygon's two triangles share
// their diagonal, so each sample is tested against it once and then against the triangle on
// its side (sample_quad.cpp). Every lane computes exactly the float arithmetic of the scalar
// test (no fused multiply-adds: -ffp-contract=off), so every target claims the same samples.
#include <cstddef>
#include <cstdint>

namespace reyes::raster {

// A canonical edge in float, and the side (+1 or -1) its triangle lies on. A sample is
// claimed where dx * (y - ay) - dy * (x - ax), times side, is positive, or where it is zero
// and side is +1 (each sample on a shared edge is claimed by one side only).
struct EdgeF {
  float ax, ay, dx, dy, side;
};

struct BoxF {
  float x0, x1, y0, y1;  // inclusive; empty when x0 > x1
};

// The first triangle (diag, a1, b1, box1) and the second (diag's other side, a2, b2, box2).
// A lone triangle has an empty box2.
struct PairTest {
  EdgeF diag, a1, b1, a2, b2;
  BoxF box1, box2;
};

// One row of pixels' samples: for each of `pixels` pixels p, the n samples at x[p * stride
// + i], y[...] (i < n; their stratum columns col[i]), asked only about the columns in
// [c0[p], c1[p]]. `readable` floats may be read from x and y, `col_readable` from col: lanes
// past a pixel's n are read when there are enough, and ignored.
struct RowRun {
  const float *x, *y, *col;
  const float *c0, *c1;
  size_t pixels, stride, n, readable, col_readable;
};

// Where claim_row writes a row's claims, one entry each: the claimed sample's place in the
// run (p * stride + i for pixel p's sample i: x[index], y[index]) and whether the first
// triangle (1, else 0: the second) claims it. Separate arrays, so that the claims' values can
// be worked out several at a time (claim_values.h).
struct ClaimList {
  uint32_t* index;
  uint32_t* first;
};

// The claims of a row, in the order of pixel, then sample; out holds pixels * n. Returns
// their count.
size_t claim_row(const PairTest& t, const RowRun& run, const ClaimList& out);

}  // namespace reyes::raster
