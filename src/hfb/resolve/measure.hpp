// How good the block a box gets in a processing order is likely to be, measured on the cells
// of the arrangement of the planes of the box and of the boxes removed from it, with the
// estimated material of each cell: its material volume, into how many pieces it falls, and
// how narrow the subtraction makes it (paper 4.4, "Modified Processing Order").
#pragma once

#include <limits>
#include <vector>

#include "hfb/resolve/material.hpp"

namespace hfb {

struct RegionMeasure {
  double volume = 0.0;  ///< estimated material volume, model units cubed
  /// Groups of face-adjacent cells holding material: an estimate of the blocks it gives.
  int pieces = 0;
  /// Estimated material volume of the smallest piece, model units cubed (0 without pieces).
  double smallest_piece = 0.0;
  /// Smallest width, along any axis, of a run of the region's cells holding material that ends
  /// on the face of a removed box (a feature the subtraction made); model units, infinity when
  /// there is none.
  double narrowest = std::numeric_limits<double>::infinity();
};

/// Measures `box` minus the union of `removed` (boxes not overlapping it may be included).
RegionMeasure measure_region(const Box& box, const std::vector<Box>& removed,
                             const MaterialVolume& volume);

/// Thresholds below which a block counts as tiny or narrow; model units.
struct QualityThresholds {
  double tiny_volume = 0.0;   ///< model units cubed
  double narrow_width = 0.0;  ///< model units
};

/// A region with material whose smallest piece is tiny or that has a narrow feature.
bool is_poor(const RegionMeasure& m, const QualityThresholds& t);

}  // namespace hfb
