// Block snapping and shrinking (paper 4.4), before the conflict graph: boxes whose parallel
// faces are closer than a grid unit are made to touch, and overlapping boxes are shrunk apart
// where the surface stays covered. Both reduce conflicts, cycles and so splits, and avoid the
// thin slivers that close planes would cut. Unlike the reference, every move is checked: a box
// that grows is re-checked exactly against the obstacles and the size limits, a box that
// shrinks may only give up faces another box still covers.
#pragma once

#include <vector>

#include "hfb/grow/coverage.hpp"
#include "hfb/grow/grow.hpp"
#include "hfb/grow/size_limits.hpp"
#include "hfb/resolve/conflict.hpp"

namespace hfb {

struct SnapOptions {
  /// Parallel faces of two boxes closer than this are snapped together; model units (0
  /// disables snapping; negative: one grid unit, the paper's default).
  double distance = -1.0;
  /// Shrink overlapping boxes apart where coverage allows.
  bool shrink = true;
};

struct SnapStats {
  int snapped = 0;  ///< faces moved onto another box's face
  int shrunk = 0;   ///< overlaps removed by shrinking a box
};

/// What the moves are checked against.
struct SnapContext {
  const Mesh& mesh;
  const ObstacleSets& obstacles;
  const SizeLimits& limits;
  const CoverageIndex& coverage;
};

/// Moves faces of `boxes` in place. Coverage of the faces the boxes jointly cover is kept.
SnapStats snap_and_shrink(std::vector<PlacedBox>& boxes, const SnapContext& context,
                          const SnapOptions& options);

}  // namespace hfb
