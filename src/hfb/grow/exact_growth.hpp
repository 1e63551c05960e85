// Exact maximal box growth (`--growth exact`): every face of the box is pushed outwards to
// its exact limit given the obstacles, in rounds of bounded steps so that the box inflates
// evenly instead of running along one axis. No grid is involved; the result is valid by
// construction and maximal: no face can move outwards at all.
#pragma once

#include "hfb/grow/obstacles.hpp"
#include "hfb/grow/size_limits.hpp"

namespace hfb {

enum class GrowthOrder {
  even,           ///< all faces together: the box inflates evenly
  lateral_first,  ///< across the milling axis first, then along it: wide boxes
};

struct ExactGrowthOptions {
  GrowthOrder order = GrowthOrder::even;
  /// Smallest step of a face per round, model units (> 0). The stage sets it to the field grid
  /// spacing.
  double min_step = 1.0;
  /// Step of a face per round as a fraction of the box's current extent along that axis
  /// (> 0; 0.25 inflates by a quarter per round).
  double growth_rate = 0.25;
};

/// Grows `seed` (valid for `d`) into a maximal valid box inside `limits`.
Box grow_exact(const Box& seed, Direction d, const ObstacleSet& obstacles, const SizeLimits& limits,
               const ExactGrowthOptions& options);

/// Largest valid box inside `outer` that contains `seed` (itself valid), grown the same way:
/// how a box proposed by another method is shrunk until it is valid.
Box shrink_to_valid(const Box& seed, const Box& outer, Direction d, const ObstacleSet& obstacles,
                    const SizeLimits& limits, const ExactGrowthOptions& options);

}  // namespace hfb
