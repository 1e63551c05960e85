// One colour per milling direction, shared by report.html and preview.png so that both read
// the same way (Tableau's 10-colour palette: distinct, also in print).
#pragma once

#include <array>
#include <cstdint>

#include "hfb/core/geometry.hpp"

namespace hfb {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Indexed by Direction: +x -x +y -y +z -z.
inline constexpr std::array<Rgb, 6> direction_colours = {{
    {225, 87, 89},    // +x red
    {118, 183, 178},  // -x teal
    {89, 161, 79},    // +y green
    {237, 201, 72},   // -y yellow
    {78, 121, 167},   // +z blue
    {242, 142, 43},   // -z orange
}};

inline Rgb colour_of(Direction d) {
  return direction_colours[static_cast<int>(d)];
}

}  // namespace hfb
