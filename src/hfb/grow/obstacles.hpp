// What a box milled along one direction must not contain: the triangles that face against
// the direction (and points too deep inside the solid, under a height limit). A box is valid
// for the direction exactly when no obstacle meets its open interior; touching its boundary
// is allowed (a face lying in the base plane is the block's base). Every predicate here is
// exact: evaluated with interval arithmetic and recomputed with rationals when in doubt.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "hfb/core/box_tree.hpp"
#include "hfb/core/geometry.hpp"

namespace hfb {

/// A closed triangle; a point is a triangle with three equal corners.
using Corners = std::array<Vec3, 3>;

/// Exact: does the closed triangle meet the open interior of the box?
bool triangle_meets_open_box(const Corners& triangle, const Box& box);

/// Exact: moving the face of `box` on `axis` at `side` (+1: hi, -1: lo) outwards to `bound`,
/// the first position at which the triangle would meet the open interior of the grown box.
/// nullopt when it never does before `bound`. The result is rounded towards the box, so a
/// face placed there keeps the box valid.
std::optional<double> advance_limit(const Corners& triangle, const Box& box, int axis, int side,
                                    double bound);

/// Exact: does the closed triangle meet the open rectangle {p : p[axis] = value, p[u] in
/// (rect.lo[u], rect.hi[u]) for the other two axes u}? `rect`'s extent along `axis` is ignored.
bool triangle_meets_open_rectangle(const Corners& triangle, int axis, double value,
                                   const Box& rect);

/// The obstacles for one direction, with a tree for fast queries.
class ObstacleSet {
 public:
  ObstacleSet() = default;
  explicit ObstacleSet(std::vector<Corners> obstacles);

  [[nodiscard]] std::size_t size() const { return obstacles_.size(); }
  /// Exact: does any obstacle meet the open interior of `box`?
  [[nodiscard]] bool meets_open_box(const Box& box) const;
  /// The same, ignoring the obstacles for which `excused` returns true.
  [[nodiscard]] bool meets_open_box(const Box& box,
                                    const std::function<bool(const Corners&)>& excused) const;
  /// Exact: how far the face of `box` on (`axis`, `side`) can move towards `bound` with the
  /// box staying valid (`bound` itself when nothing is in the way). Assumes `box` is valid.
  [[nodiscard]] double advance_limit(const Box& box, int axis, int side, double bound) const;

 private:
  std::vector<Corners> obstacles_;
  std::vector<Box> bounds_;
  BoxTree tree_;
};

}  // namespace hfb
