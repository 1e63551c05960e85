#include "hfb/core/geometry.hpp"

namespace hfb {

Vec3 unit_vector(Direction d) {
  Vec3 v = Vec3::Zero();
  v[axis_of(d)] = sign_of(d);
  return v;
}

std::string_view to_string(Direction d) {
  static constexpr std::array<std::string_view, 6> names = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return names[static_cast<int>(d)];
}

std::optional<Direction> parse_direction(std::string_view text) {
  for (Direction d : all_directions) {
    if (to_string(d) == text) return d;
  }
  return std::nullopt;
}

}  // namespace hfb
