#pragma once
// Colour-space conversions of the Shading Language (color "space" (a, b, c) and
// ctransform), over whole grids, in place on three float channels c[0..2][i].
// The spaces, named case-insensitively as in RSL:
//   "rgb"  linear RGB with the Rec.709/sRGB primaries and D65 white (no transfer curve).
//   "hsv"  hue, saturation, value (Foley & van Dam); hue in [0,1), not degrees.
//   "hsl"  hue, saturation, lightness; hue in [0,1).
//   "xyz"  CIE XYZ of that RGB: white (1,1,1) is D65, (0.9505, 1, 1.089).
//   "xyY"  CIE chromaticity x, y and luminance Y.
//   "YIQ"  NTSC luma and chroma; Y is 0.299 r + 0.587 g + 0.114 b.
// These follow PRMan's and OSL's conventions (OSL's default colour system is "Rec709").
// Greys (and black) have hue 0 and saturation 0; black in xyY takes the white point's
// chromaticity. Round trips hold to 1e-5 for colours in [0,1]^3.
#include <cstddef>
#include <string_view>

namespace reyes::shadeops {

enum class ColorSpace { RGB, HSV, HSL, XYZ, XYY, YIQ };

bool parse_color_space(std::string_view name, ColorSpace& out);  // false if unknown

void to_rgb(ColorSpace from, float* const* c, size_t n);  // in place, c[0..2][i]
void from_rgb(ColorSpace to, float* const* c, size_t n);

}  // namespace reyes::shadeops
