#include "hfb/grow/exact_growth.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace hfb {
namespace {

// One face moves towards `target` as far as the obstacles allow; returns whether it moved.
bool advance_face(Box& box, int axis, int side, double target, const ObstacleSet& obstacles) {
  double& face = side > 0 ? box.hi[axis] : box.lo[axis];
  if (face == target) return false;
  const double reached = obstacles.advance_limit(box, axis, side, target);
  if (reached == face) return false;
  face = reached;
  return true;
}

// The coordinate at most `cap` from `from` towards `sign`: from + sign * cap, stepped back where
// rounding put it further (so that the grown extent, computed as hi - lo, respects the cap).
double within_cap(double from, double cap, int sign) {
  double value = from + sign * cap;
  while (sign * (value - from) > cap) value = std::nextafter(value, from);
  return value;
}

// Inflates the box along the axes in `axes` until none of their faces can move.
void inflate(Box& box, const std::vector<int>& axes, const Box& outer, Direction d,
             const ObstacleSet& obstacles, const SizeLimits& limits,
             const ExactGrowthOptions& options) {
  for (bool moved = true; moved;) {
    moved = false;
    for (int axis : axes) {
      const double step = std::max(options.min_step, options.growth_rate * box.extent()[axis]);
      const double cap = limits.max_extent(box, axis, d);
      const double up =
          std::min({outer.hi[axis], box.hi[axis] + step, within_cap(box.lo[axis], cap, +1)});
      moved = advance_face(box, axis, +1, std::max(up, box.hi[axis]), obstacles) || moved;
      const double down =
          std::max({outer.lo[axis], box.lo[axis] - step, within_cap(box.hi[axis], cap, -1)});
      moved = advance_face(box, axis, -1, std::min(down, box.lo[axis]), obstacles) || moved;
    }
  }
}

}  // namespace

Box shrink_to_valid(const Box& seed, const Box& outer, Direction d, const ObstacleSet& obstacles,
                    const SizeLimits& limits, const ExactGrowthOptions& options) {
  assert(options.min_step > 0.0 && options.growth_rate > 0.0);
  Box box = seed;
  const int a = axis_of(d);
  if (options.order == GrowthOrder::lateral_first) {
    inflate(box, {(a + 1) % 3, (a + 2) % 3}, outer, d, obstacles, limits, options);
  }
  inflate(box, {a, (a + 1) % 3, (a + 2) % 3}, outer, d, obstacles, limits, options);
  return box;
}

Box grow_exact(const Box& seed, Direction d, const ObstacleSet& obstacles, const SizeLimits& limits,
               const ExactGrowthOptions& options) {
  return shrink_to_valid(seed, limits.domain, d, obstacles, limits, options);
}

}  // namespace hfb
