// The hider's path for a whole micropolygon: its two triangles a b d and a d c share the
// diagonal a-d (the first's E20 and the second's E01: the same canonical edge), so a sample
// is tested against the diagonal once and then against the triangle on its side. A pixel's
// samples in the strata rows the bound reaches are tested at once in float, in SIMD
// (claim_scan.h); only the samples a triangle claims go on (their barycentrics from the
// exact double edges, their depths and colours: claim_values.h), in the order of their index. Every
// edge test of the hider goes through here, in the same float arithmetic on the same canonical
// edges, so two micropolygons sharing an edge still claim each sample on it exactly once.
#include <cmath>

#include "common/core/math.h"
#include "common/reyes/claim_scan.h"
#include "common/reyes/raster_triangle.h"
#include "common/reyes/sample_buffer.h"

namespace reyes {

using namespace raster;

namespace {

// Claims found at a time (a row of pixels, fewer when they hold more samples).
constexpr int kMaxClaims = 1024;

EdgeF edge_f(const Edge& e, double ref) {
  return {static_cast<float>(e.ax), static_cast<float>(e.ay), static_cast<float>(e.dx),
          static_cast<float>(e.dy), ref > 0.0 ? 1.0f : -1.0f};
}

BoxF box_f(const RasterTriangle& t) { return {t.x0, t.x1, t.y0, t.y1}; }

// One triangle (t2 null) or a micropolygon's two.
PairTest pair_test(const RasterTriangle& t1, const RasterTriangle* t2) {
  const EdgeF a1 = edge_f(t1.E01, t1.r01), b1 = edge_f(t1.E12, t1.r12);
  return {edge_f(t1.E20, t1.r20),
          a1,
          b1,
          t2 ? edge_f(t2->E12, t2->r12) : a1,
          t2 ? edge_f(t2->E20, t2->r20) : b1,
          box_f(t1),
          t2 ? box_f(*t2) : BoxF{1.0f, 0.0f, 1.0f, 0.0f}};
}

}  // namespace

void SampleBuffer::sample_quad(const Grid& g, int ia, int ib, int ic, int id, uint8_t keep,
                               const InsertOptions& opt, const PixelRect& pixels) {
  const RasterTriangle t1(g, ia, ib, id), t2(g, ia, id, ic);
  // Split cleanly only when b and c lie on opposite sides of the diagonal; a folded or
  // degenerate micropolygon goes triangle by triangle (its halves may overlap).
  if (t1.degenerate() || t2.degenerate() || (t1.r20 > 0.0) == (t2.r01 > 0.0)) {
    if (!t1.degenerate()) sample_batched(g, t1, nullptr, ia, keep, opt, pixels);
    if (!t2.degenerate()) sample_batched(g, t2, nullptr, ia, keep, opt, pixels);
    return;
  }
  sample_batched(g, t1, &t2, ia, keep, opt, pixels);
}

void SampleBuffer::sample_batched(const Grid& g, const RasterTriangle& t1, const RasterTriangle* t2,
                                  int flat, uint8_t keep, const InsertOptions& opt,
                                  const PixelRect& pixels) {
  const PairTest test = pair_test(t1, t2);
  const float bx0 = t2 ? std::min(t1.x0, t2->x0) : t1.x0,
              bx1 = t2 ? std::max(t1.x1, t2->x1) : t1.x1;
  const float by0 = t2 ? std::min(t1.y0, t2->y0) : t1.y0,
              by1 = t2 ? std::max(t1.y1, t2->y1) : t1.y1;
  // Clamped one past each end, so that a range outside the pixels stays empty.
  const int qx0 = floor_clamped(bx0, pixels.x0, pixels.x1 + 1);
  const int qx1 = floor_clamped(bx1, pixels.x0 - 1, pixels.x1);
  const int qy0 = floor_clamped(by0, pixels.y0, pixels.y1 + 1);
  const int qy1 = floor_clamped(by1, pixels.y0 - 1, pixels.y1);
  const int xs = layout_.xs, ys = layout_.ys, S = layout_.per_pixel();
  if (qx0 > qx1 || qy0 > qy1) return;
  // Room for two rows' claims (those found so far and the next row's), and the widest
  // vector's lanes past them (claim_values.h).
  const size_t row_room = size_t(std::max(kMaxClaims, S)), room = 2 * row_room + 16;
  if (claim_index_.size() < room) {
    claim_index_.assign(room, 0);
    claim_first_.assign(room, 0);
    claim_values_.assign(10 * room, 0.0f);
  }
  // Each pixel column's strata columns the bound reaches (the same on every row).
  claim_c0_.resize(qx1 - qx0 + 1);
  claim_c1_.resize(qx1 - qx0 + 1);
  for (int px = qx0; px <= qx1; ++px) {
    int s0, s1;
    strata_in(bx0, bx1, px, xs, s0, s1);
    claim_c0_[px - qx0] = static_cast<float>(s0), claim_c1_[px - qx0] = static_cast<float>(s1);
  }
  size_t found = 0;
  for (int py = qy0; py <= qy1; ++py) {
    int sy0, sy1;
    strata_in(by0, by1, py, ys, sy0, sy1);
    if (sy0 > sy1) continue;
    // The whole strata rows sy0..sy1 of each pixel, asked only about its columns; as many
    // pixels at a time as kMaxClaims holds.
    const int k0 = sy0 * xs, n = (sy1 - sy0 + 1) * xs;
    const int step = std::max(1, kMaxClaims / n);
    for (int p0 = qx0; p0 <= qx1; p0 += step) {
      const int pixels = std::min(step, qx1 - p0 + 1);
      const size_t at = layout_.pixel_base(p0, py) + k0;
      const RowRun run{&x_[at],
                       &y_[at],
                       &stratum_col_[k0],
                       &claim_c0_[p0 - qx0],
                       &claim_c1_[p0 - qx0],
                       size_t(pixels),
                       size_t(S),
                       size_t(n),
                       x_.size() - at,
                       stratum_col_.size() - k0};
      // The claims of the micropolygon's rows go on together (fewer, longer runs for
      // claim_values), as sample indexes.
      const size_t got =
          claim_row(test, run, {claim_index_.data() + found, claim_first_.data() + found});
      for (size_t h = found; h < found + got; ++h) claim_index_[h] += static_cast<uint32_t>(at);
      found += got;
      if (found > row_room) {
        take_claims(g, t1, t2, found, flat, keep, opt);
        found = 0;
      }
    }
  }
  if (found > 0) take_claims(g, t1, t2, found, flat, keep, opt);
}

}  // namespace reyes
