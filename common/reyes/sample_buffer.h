#pragma once
// The samples of one bucket's sample region (bucket + filter apron) and the hider that
// fills them from micropolygons. Two storage paths: a plain nearest-depth buffer when
// everything in the bucket is opaque, and per-sample fragment lists (an A-buffer,
// composited front to back) when something may be transparent.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "common/core/block_vector.h"
#include "common/core/box.h"
#include "common/core/dissolve.h"
#include "common/geometry/shape.h"
#include "common/reyes/claim_scan.h"
#include "common/reyes/claim_values.h"
#include "common/reyes/grid.h"
#include "common/scene/options.h"
#include "common/scene/solids.h"

namespace reyes {

class SolidFilter;
namespace raster {
struct RasterTriangle;
}

struct SampleLayout {
  PixelRect region;  // pixels whose samples are stored
  int xs = 1, ys = 1;
  int per_pixel() const { return xs * ys; }
  size_t count() const { return size_t(region.width()) * region.height() * per_pixel(); }
  size_t pixel_base(int px, int py) const {
    return (size_t(py - region.y0) * region.width() + (px - region.x0)) * per_pixel();
  }
};

// Which sample dimensions a bucket needs beyond (x, y): time only where something moves,
// lens position only with depth of field.
struct SampleDims {
  bool time = false, lens = false;
  double shutter_open = 0, shutter_close = 0;
};

// Sample positions in raster space: stratified, jittered per (seed, pixel, sample index).
// Sample k of a pixel lies in stratum (k % xs, k / xs); the hider relies on it to test only
// the strata a micropolygon's bound overlaps.
void sample_positions(const SampleLayout& layout, bool jitter, uint32_t seed, std::vector<float>& x,
                      std::vector<float>& y);
// Times and lens positions, each stratified over the pixel's samples and decorrelated from
// (x, y) and from each other by hashed permutations of the strata (per pixel).
// by_stratum[pixel base + m] is the index of the pixel's sample in time stratum m.
void sample_times(const SampleLayout& layout, uint32_t seed, double open, double close,
                  std::vector<float>& t, std::vector<uint16_t>& by_stratum);
void sample_lens(const SampleLayout& layout, uint32_t seed, std::vector<float>& lu,
                 std::vector<float>& lv);

// One surface a sample composites, as the A-buffer's resolve uses it: opacity clamped to
// [0, 1]; a matte surface hides what lies behind it but adds nothing.
struct SampleLayer {
  float z;
  Color C, O;
  bool matte;
};

struct HiderStats {
  uint64_t micropolygons = 0;
  uint64_t sample_hits = 0;
  uint64_t fragments_culled = 0;      // hidden behind opaque layers: never stored or freed
  uint64_t micropolygons_hidden = 0;  // behind every sample they reach: not rasterized
};

class SampleBuffer {
 public:
  SampleBuffer(const SampleLayout& layout, bool jitter, uint32_t seed, bool use_fragments,
               const Limits& limits, const SampleDims& dims = {});

  // Rasterizes every micropolygon of a shaded grid whose raster positions are filled.
  struct InsertOptions {
    bool matte = false, smooth = true, backface_cull = false, perspective = true;
    double near_clip = 0, far_clip = 1e30;
    // Thin lens (see Camera): zero coc means no depth of field.
    float coc_x = 0, coc_y = 0, inv_focal_distance = 0;
    // The shape of a grid with holes (grid.keep): asked about the samples on their edges.
    const Shape* trim = nullptr;
    // Level of detail (DetailRange transitions): only samples whose dissolve value falls in
    // this window are kept, so two representations cross-dissolve (common/core/dissolve.h).
    DissolveWindow dissolve;
    // The solid leaf the grid bounds (Attributes::solid_leaf; 0: none). Its fragments need
    // the A-buffer (use_fragments first) and hide nothing until resolve() has applied the
    // solid's operations (set_solids).
    uint16_t solid_leaf = 0;
    // Micropolygons behind what every sample they reach holds are skipped (nearer_everywhere).
    bool cull_hidden = true;
  };
  // The frame's solids, for grids inserted with a solid_leaf; must outlive resolve().
  void set_solids(const SolidTable* solids);
  void insert(const Grid& grid, const InsertOptions& opt);
  // For grids that move (grid.raster_keys) or are seen through a lens: each sample sees the
  // micropolygon where it is at the sample's time and lens position.
  void insert_blurred(const Grid& grid, const InsertOptions& opt);
  // Composites fragment lists; after this, color/alpha/depth hold the final sample values.
  void resolve();
  // The surfaces sample i composites, front to back (deep output): after resolve(), every
  // fragment resolve() used, or the depth buffer's one surface; `scratch` is working memory.
  void sample_layers(size_t i, std::vector<int32_t>& scratch, std::vector<SampleLayer>& out) const;

  const SampleLayout& layout() const { return layout_; }
  const std::vector<float>& x() const { return x_; }
  const std::vector<float>& y() const { return y_; }
  const Color& color(size_t i) const { return color_[i]; }
  const Color& alpha(size_t i) const { return alpha_[i]; }
  float depth(size_t i) const { return depth_[i]; }
  // Arbitrary output variables: from now on each sample keeps `floats` AOV values of its
  // surfaces (grid.aov, interpolated like Ci and composited like it); 0: none.
  void keep_aovs(int floats);
  int aov_floats() const { return aov_floats_; }
  const float* aov(size_t i) const { return &aov_[i * aov_floats_]; }
  // Depth midpoint shadow maps need: from now on each sample also keeps the depth of its
  // second nearest surface, and filtered_depth gives the midpoint of the two (infinity when
  // nothing lies behind the nearest: a last surface never shadows itself).
  void keep_second_depth() {
    depth2_.assign(depth_.size(), std::numeric_limits<float>::infinity());
  }
  float filtered_depth(size_t i) const {
    if (depth2_.empty()) return depth_[i];
    return depth2_[i] == std::numeric_limits<float>::infinity() ? depth2_[i]
                                                                : 0.5f * (depth_[i] + depth2_[i]);
  }
  // Occlusion culling: whether every sample of the pixels the raster box `b` reaches (in the
  // region) already holds a surface nearer than b.lo.z that hides what lies behind it (the
  // depth buffer's nearest, or the A-buffer's cull depth), so that nothing within b can be
  // seen. Always false where a surface behind the nearest matters (a midpoint depth filter)
  // or surfaces hide nothing while inserted (solids).
  bool hides(const Box3& b) const;
  const HiderStats& stats() const { return stats_; }
  bool uses_fragments() const { return use_fragments_; }
  // From now on keep fragment lists (a grid turned out not to be opaque: its shader set Oi
  // below 1): each sample's surface so far becomes its first fragment, so the result is what
  // the A-buffer would have made from the start.
  void use_fragments();
  size_t memory_bytes() const;

 private:
  struct Fragment {
    float z;
    uint32_t order;
    int32_t next;
    bool matte;
    uint16_t solid;  // the solid leaf and facing (SolidFilter's tag); 0: not in a solid
    Color C, O;
  };
  // The samples of micropolygon a b c d (grid vertices; a-b and c-d along u) within
  // `pixels` (an inclusive range) as its triangles a b d and a d c (sample_quad.cpp).
  void sample_quad(const Grid& g, int a, int b, int c, int d, uint8_t keep,
                   const InsertOptions& opt, const PixelRect& pixels);
  // The samples triangle t1 (and t2, its neighbour across t1's E20, when given) claims,
  // tested a pixel's strata rows at a time (claim_scan.h); written with the flat vertex's values
  // when not smooth.
  void sample_batched(const Grid& g, const raster::RasterTriangle& t1,
                      const raster::RasterTriangle* t2, int flat, uint8_t keep,
                      const InsertOptions& opt, const PixelRect& pixels);
  // The first `found` claims (claim_index_ as sample indexes, claim_first_) of a micropolygon
  // whose triangles are t1 and t2: their values (claim_values), then for each its clipping,
  // trim and dissolve, and the write, in order.
  void take_claims(const Grid& g, const raster::RasterTriangle& t1,
                   const raster::RasterTriangle* t2, size_t found, int flat, uint8_t keep,
                   const InsertOptions& opt);
  // take_claims on the depth path when no AOV, second depth, trim or dissolve asks more: the
  // claims' values written where they are nearest (`flat`: the colour of every claim, when the
  // grid is not smooth).
  void write_nearest(const raster::ClaimValueArrays& vals, size_t found, const InsertOptions& opt,
                     const Color* flat);
  void write(size_t i, float z, const Color& C, const Color& O, bool matte,
             const float* aov = nullptr);
  // write() once culled() has said no (take_claims asks it before it needs the colours).
  void write_unculled(size_t i, float z, const Color& C, const Color& O, bool matte,
                      const float* aov);
  void write_fragment(size_t i, float z, const Color& C, const Color& O, bool matte,
                      const float* aov);
  // Whether every sample of `pixels` (an inclusive range) already holds an opaque surface
  // nearer than a micropolygon whose vertices lie at depths zmin..zmax, so that it could
  // change no sample (its hits would all be culled): it is then not rasterized at all.
  bool nearer_everywhere(const PixelRect& pixels, float zmin, float zmax) const;
  // A surface at depth z at sample i, at or behind where the sample is already opaque
  // (nearest, or opaque enough): counted, kept as the second depth if nearer, and true:
  // nothing more to write. Asked before a sample's colours are interpolated.
  bool culled(size_t i, float z);
  // Whether micropolygon (a b c d: grid vertices) is drawn (backface culling); sets the
  // solid tag of a solid grid's micropolygon.
  bool facing(const Grid& g, int ia, int ib, int ic, int id, const InsertOptions& opt);
  // Of a sample's sorted fragments, drops the solid surfaces that do not bound their solid.
  // (Also for sample_layers: the deep layers are the same surfaces.)
  void apply_solids(std::vector<int32_t>& list) const;
  // The grid's AOV values at a sample (barycentric in the triangle a b c, or the flat
  // vertex when not smooth) in aov_sample_; null when no AOVs are kept.
  const float* aov_at(const Grid& g, int a, int b, int c, float l0, float l1, float l2, bool smooth,
                      int flat);
  void copy_aov(float* dst, const float* src, bool matte) const;
  void behind(size_t i, float z) {  // a surface at z is behind sample i's nearest
    if (!depth2_.empty() && z < depth2_[i]) depth2_[i] = z;
  }
  // Frees the fragments of sample i hidden behind the layers that reach othreshold.
  void compact(size_t i);
  void sorted_fragments(size_t i, std::vector<int32_t>& list) const;
  // How many of a sample's sorted fragments are composited: up to and with the one where it
  // reaches othreshold (the rest can never be seen), which sets `opaque`.
  // `through_solids`: a solid's fragments hide nothing (before apply_solids has run).
  size_t composited_count(const std::vector<int32_t>& sorted, bool* opaque = nullptr,
                          bool through_solids = false) const;

  SampleLayout layout_;
  bool use_fragments_;
  Limits limits_;
  std::vector<float> x_, y_;
  std::vector<float> stratum_col_;          // of each sample of a pixel (as a float, for SIMD)
  std::vector<float> claim_c0_, claim_c1_;  // sample_batched's scratch: strata columns
  std::vector<uint32_t> claim_index_, claim_first_;  // and the claims of a row
  std::vector<float> claim_values_;                  // and their values (10 arrays)
  std::vector<float> t_, lu_, lv_;                   // only where the bucket needs them
  std::vector<uint16_t> by_stratum_;                 // samples of a pixel in time order
  double shutter_open_ = 0, shutter_close_ = 0;
  std::vector<float> depth_;
  std::vector<float> depth2_;  // second nearest surfaces (keep_second_depth), else empty
  std::vector<Color> color_, alpha_;
  int aov_floats_ = 0;
  std::vector<float> aov_;         // aov_floats_ per sample: nearest surface, then the result
  std::vector<float> frag_aov_;    // aov_floats_ per fragment pool slot
  std::vector<float> aov_sample_;  // one sample's values, while it is written
  // A-buffer: per-sample singly linked lists in one pool, freed slots on a free list.
  // In this mode depth_ is the cull depth: fragments at or behind it cannot be seen.
  std::vector<int32_t> head_;
  int32_t free_ = -1;
  std::vector<int32_t> scratch_;
  std::vector<uint16_t> count_;
  BlockVector<Fragment> pool_;  // in blocks: growing never copies the A-buffer
  uint32_t order_ = 0;
  uint16_t solid_ = 0;      // the solid leaf of the grid being inserted
  uint16_t solid_tag_ = 0;  // and with the facing of the micropolygon being inserted
  // Set by set_solids for a frame with solids; its scratch changes in const methods.
  mutable std::shared_ptr<SolidFilter> solid_filter_;
  HiderStats stats_;
};

}  // namespace reyes
