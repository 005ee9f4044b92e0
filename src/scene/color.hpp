// Colours as scenes write them: "#rrggbb", "#rrggbbaa" or a name (Okabe-Ito's colour-blind safe
// palette plus plain names).
#pragma once

#include <string>

namespace cardan {

struct Color {
  float r = 0, g = 0, b = 0, a = 1;   // 0..1, straight (not premultiplied) alpha
};

// Throws std::invalid_argument listing the accepted forms.
Color parse_color(const std::string& text);

// Colour `rgb` (0xRRGGBB) with alpha a.
Color color_from_rgb(unsigned rgb, float a = 1);

}  // namespace cardan
