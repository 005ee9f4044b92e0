#include "scene/color.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace cardan {

namespace {

struct NamedColor {
  const char* name;
  unsigned rgb;
};

constexpr NamedColor kNamed[] = {
    {"black", 0x000000},  {"white", 0xFFFFFF},   {"gray", 0x808080},    {"grey", 0x808080},
    {"blue", 0x0072B2},   {"orange", 0xE69F00},  {"green", 0x009E73},   {"red", 0xD55E00},
    {"sky", 0x56B4E9},    {"purple", 0xCC79A7},  {"yellow", 0xF0E442},  {"vermillion", 0xD55E00},
};

}  // namespace

Color color_from_rgb(unsigned rgb, float a) {
  return {((rgb >> 16) & 0xFF) / 255.0f, ((rgb >> 8) & 0xFF) / 255.0f, (rgb & 0xFF) / 255.0f, a};
}

Color parse_color(const std::string& text) {
  for (const auto& c : kNamed)
    if (text == c.name) return color_from_rgb(c.rgb);
  if (!text.empty() && text[0] == '#' && (text.size() == 7 || text.size() == 9) &&
      std::all_of(text.begin() + 1, text.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); })) {
    unsigned v = static_cast<unsigned>(std::stoul(text.substr(1, 6), nullptr, 16));
    float a = text.size() == 9 ? static_cast<float>(std::stoul(text.substr(7, 2), nullptr, 16)) / 255.0f : 1.0f;
    return color_from_rgb(v, a);
  }
  std::string names;
  for (const auto& c : kNamed) names += std::string(names.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("colour \"" + text + "\" is not #rrggbb, #rrggbbaa or one of " + names);
}

}  // namespace cardan
