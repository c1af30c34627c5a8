#pragma once
// The RenderMan pixel filters, as functions of the offset (in pixels) from the pixel centre.
#include "common/scene/options.h"

namespace reyes {

// Every filter here is separable: weight(dx, dy) = weight_1d(dx, xwidth) * weight_1d(dy, ywidth).
float filter_weight_1d(FilterKind kind, float d, float width);
float filter_weight(const FilterSpec& f, float dx, float dy);
// How many pixels beyond a bucket edge the filter reaches (the sample apron).
int filter_apron(const FilterSpec& f);

}  // namespace reyes
