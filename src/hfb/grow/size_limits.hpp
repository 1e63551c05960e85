// Limits on the size of a box: the region boxes may occupy (the solid's bounding box: a
// block is the solid inside its box, so growing beyond it buys nothing) and the machine's work
// volume.
#pragma once

#include <optional>

#include "hfb/core/geometry.hpp"

namespace hfb {

struct SizeLimits {
  Box domain;  ///< boxes stay inside (model units)
  /// Work volume (X, Y, Z) in model units: a box's extent along its milling axis is at most Z,
  /// and its other two extents fit X and Y either way round. nullopt: unlimited.
  std::optional<Vec3> chamber;

  /// Largest extent the box may have along `axis` given its other extents.
  [[nodiscard]] double max_extent(const Box& box, int axis, Direction d) const;
  /// Whether the box respects the chamber.
  [[nodiscard]] bool admits(const Box& box, Direction d) const;
  /// Whether the box lies in the domain and respects the chamber.
  [[nodiscard]] bool holds(const Box& box, Direction d) const {
    return domain.contains(box) && admits(box, d);
  }
};

}  // namespace hfb
