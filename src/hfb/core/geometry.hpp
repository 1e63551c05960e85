// Basic geometric vocabulary shared by every stage: points, milling directions and
// axis-aligned boxes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hfb {

using Vec3 = Eigen::Vector3d;

/// One of the six milling directions. A block milled along +z has its base at its minimum z
/// and its height-field surface above it.
enum class Direction : std::uint8_t { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

inline constexpr std::array<Direction, 6> all_directions = {Direction::pos_x, Direction::neg_x,
                                                            Direction::pos_y, Direction::neg_y,
                                                            Direction::pos_z, Direction::neg_z};

/// Coordinate axis of a direction: 0 = x, 1 = y, 2 = z.
constexpr int axis_of(Direction d) {
  return static_cast<int>(d) / 2;
}
/// +1 or -1.
constexpr int sign_of(Direction d) {
  return static_cast<int>(d) % 2 == 0 ? 1 : -1;
}
constexpr Direction make_direction(int axis, int sign) {
  return static_cast<Direction>(axis * 2 + (sign > 0 ? 0 : 1));
}
constexpr Direction opposite(Direction d) {
  return make_direction(axis_of(d), -sign_of(d));
}
/// Unit vector of a direction.
Vec3 unit_vector(Direction d);
/// "+x", "-x", "+y", "-y", "+z" or "-z".
std::string_view to_string(Direction d);
/// Parses the names produced by to_string; nullopt for anything else.
std::optional<Direction> parse_direction(std::string_view text);

/// Closed axis-aligned box [lo, hi]. Empty when lo > hi on some axis.
struct Box {
  Vec3 lo = Vec3::Constant(1.0);
  Vec3 hi = Vec3::Constant(-1.0);

  [[nodiscard]] bool empty() const { return (lo.array() > hi.array()).any(); }
  [[nodiscard]] Vec3 extent() const { return (hi - lo).cwiseMax(0.0); }
  [[nodiscard]] Vec3 center() const { return 0.5 * (lo + hi); }
  [[nodiscard]] double volume() const { return empty() ? 0.0 : extent().prod(); }
  [[nodiscard]] double diagonal() const { return empty() ? 0.0 : extent().norm(); }
  /// Closed containment.
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  /// Closed containment of a box.
  [[nodiscard]] bool contains(const Box& inner) const {
    return (lo.array() <= inner.lo.array()).all() && (inner.hi.array() <= hi.array()).all();
  }
  /// True when the two boxes share interior points (touching faces do not count).
  [[nodiscard]] bool overlaps_interior(const Box& other) const {
    return (lo.array() < other.hi.array()).all() && (other.lo.array() < hi.array()).all();
  }
  /// True when the closed boxes intersect.
  [[nodiscard]] bool intersects(const Box& other) const {
    return (lo.array() <= other.hi.array()).all() && (other.lo.array() <= hi.array()).all();
  }
  void extend(const Vec3& p) {
    if (empty()) {
      lo = hi = p;
    } else {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  void extend(const Box& b) {
    if (b.empty()) return;
    extend(b.lo);
    extend(b.hi);
  }
  [[nodiscard]] Box intersection(const Box& other) const {
    return {lo.cwiseMax(other.lo), hi.cwiseMin(other.hi)};
  }
  /// Corner `corner` (0..7): bit a set = the upper coordinate along axis a.
  [[nodiscard]] Vec3 corner(int corner) const {
    return {(corner & 1) != 0 ? hi.x() : lo.x(), (corner & 2) != 0 ? hi.y() : lo.y(),
            (corner & 4) != 0 ? hi.z() : lo.z()};
  }
  friend bool operator==(const Box& a, const Box& b) { return a.lo == b.lo && a.hi == b.hi; }
};

/// Inclusion-exclusion over a box's corners: given `below(corner)` (0..7, as Box::corner), a
/// cumulative measure (of everything below that corner along every axis), the measure of the
/// box. The corners are summed in a fixed order, so boxes that share corner values (the cells
/// of a grid) get exactly what each would get alone.
template <class CornerValue>
double corner_sum(const CornerValue& below) {
  double sum = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int uppers = (corner & 1) + ((corner >> 1) & 1) + ((corner >> 2) & 1);
    sum += (uppers % 2 == 1 ? 1.0 : -1.0) * below(corner);
  }
  return sum;
}

}  // namespace hfb
