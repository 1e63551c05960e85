// Global search of the orientation stage: the alignment objective on a grid of rotations, a
// spherical Fibonacci set of vertical axes times evenly spaced twists about them.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hfb/orient/normal_set.hpp"

namespace hfb {

struct SearchGrid {
  int directions = 1;  ///< vertical axes, on the upper hemisphere
  int twists = 1;      ///< twists per axis, in [0, 90) degrees
};

/// Point i of n of a spherical Fibonacci set on the upper hemisphere: equal-area bands in z,
/// longitudes advancing by the golden angle.
Eigen::Vector3d fibonacci_direction(int i, int n);

/// The rotation of sample `index` (= direction * twists + twist): it maps the sample's axis
/// to +z, then turns about +z by the sample's twist.
Eigen::Matrix3d sample_rotation(const SearchGrid& grid, int index);

/// Objective of every sample, by index; parallel, the same for any thread count.
std::vector<double> search_objectives(const NormalSet& normals, const SearchGrid& grid);

/// Up to `count` rotations of the best samples, each at least `separation` radians (modulo
/// cube rotations) from the better ones taken; ties go to the lower index.
std::vector<Eigen::Matrix3d> best_distinct_samples(const std::vector<double>& objectives,
                                                   const SearchGrid& grid, int count,
                                                   double separation);

}  // namespace hfb
