#pragma once
// The whole image (the crop window) that a frame's tiles are placed into, in one of two forms:
// the frame's float pixels (what tests, benchmarks and analyses read), or only what its
// displays write: each flat display's pixels already in its file's own type, encoded as each
// tile arrives, so an 8-bit RGBA frame keeps 4 bytes a pixel where its floats take 16 to 20.
#include <optional>
#include <vector>

#include "common/image/display_encoder.h"
#include "common/image/tile.h"
#include "common/scene/options.h"

namespace reyes {

class FrameImage {
 public:
  FrameImage() = default;
  // Float pixels. `deep`: the frame keeps its tiles' deep pixels (a deepexr Display writes
  // them); `depth`: it keeps their depth (else z() is empty: a 1920x1080 frame's depth is 8 MB).
  explicit FrameImage(const PixelRect& rect, int aov_floats = 0, bool deep = false,
                      bool depth = true);
  // What `displays` write, each display's name being the path it is written to (its extension
  // can pick the format): an EncodedDisplay for every flat display, the tiles' deep pixels for
  // a deep one; no float pixels (rgba() and z() are empty). `aov_floats`: the tiles' AOV floats
  // a pixel. Every pixel must be covered by a placed tile before the displays are written (the
  // buckets tile the frame).
  static FrameImage for_displays(const PixelRect& rect, int aov_floats,
                                 const std::vector<DisplaySpec>& displays, const Options& options);
  // Placement only: tiles hold final pixels, so stitching has no seams to blend.
  void place(const Tile& tile);
  // The same, keeping the tile's deep pixels without a copy.
  void place(Tile&& tile);
  // The whole frame's deep pixels, stitched from the tiles placed (empty when not kept).
  DeepPixels deep() const;
  const PixelRect& rect() const { return rect_; }
  const std::vector<float>& rgba() const { return rgba_; }
  const std::vector<float>& z() const { return z_; }  // empty when not kept
  int aov_floats() const { return aov_floats_; }
  const std::vector<float>& aov() const { return aov_; }
  // for_displays: display `index`'s encoded pixels (null for a deep display); else null.
  const EncodedDisplay* encoded(size_t index) const;
  // Whether the frame holds its float pixels (not made by for_displays).
  bool has_floats() const { return !for_displays_; }

 private:
  PixelRect rect_;
  std::vector<float> rgba_, z_;
  int aov_floats_ = 0;
  std::vector<float> aov_;
  bool keeps_deep_ = false;
  std::vector<DeepPixels> deep_tiles_;
  bool for_displays_ = false;
  std::vector<std::optional<EncodedDisplay>> encoded_;  // for_displays: one per display
  void place_floats(const Tile& tile);
};

}  // namespace reyes
