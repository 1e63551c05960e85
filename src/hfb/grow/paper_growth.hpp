// The paper's box growth (`--growth paper`, paper 4.2.1 "Optimization", eq. 1, Appendix A):
// from the seed, minimise the box's field energy plus barriers that keep the seed inside and
// the box within the size limits, with BFGS and a bisection line search. Unlike the paper (and
// its reference implementation), the grown box is then tested exactly against the obstacles
// and the size limits; a box that fails is shrunk until it is valid, never kept as is.
#pragma once

#include "hfb/field/field_set.hpp"
#include "hfb/grow/exact_growth.hpp"
#include "hfb/grow/obstacles.hpp"
#include "hfb/grow/size_limits.hpp"

namespace hfb {

struct PaperGrowthOptions {
  /// BFGS iterations per box at most (1..100000); the reference stopped at 100.
  int max_iterations = 200;
  /// Stop once the energy is finite and an iteration changed it by less than this (the paper:
  /// 1e-6), in node value x cell volumes: relative to the grid cell, so it means the same at
  /// every model scale (> 0).
  double energy_tolerance = 1e-6;
  /// Width t of the seed and size barriers, grid cells (the paper: a tenth of a cell; (0, 1]).
  double barrier_width = 0.1;
};

/// Minimises E(b) + barriers over the box b (grid coordinates) from the seed box enlarged by
/// t / 2, and returns the result in model units, clipped to limits.domain, holding the seed.
/// The lateral chamber sides are assigned by the seed's extents (the longer seed side gets the
/// longer tray side). Not yet checked for validity. `iterations`: BFGS iterations made.
/// Throws UsageError for options out of range.
Box minimise_box_energy(const Box& seed, Direction d, const FieldSet& fields,
                        const SizeLimits& limits, const PaperGrowthOptions& options,
                        int* iterations = nullptr);

struct PaperGrowthResult {
  Box box;              ///< valid for the direction, holds the seed
  bool shrunk = false;  ///< the exact check rejected the minimiser's box, which was shrunk
  int iterations = 0;   ///< BFGS iterations
};

/// The paper's growth of `seed` (valid for d) with strict validity: the minimiser's box if no
/// obstacle meets its open interior and the size limits admit it, else
/// shrink_to_valid(seed, that box, ...).
PaperGrowthResult grow_paper(const Box& seed, Direction d, const FieldSet& fields,
                             const ObstacleSet& obstacles, const SizeLimits& limits,
                             const PaperGrowthOptions& options,
                             const ExactGrowthOptions& shrink_options);

}  // namespace hfb
