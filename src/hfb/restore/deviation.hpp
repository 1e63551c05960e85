// How far a surface is from another (paper 4.5 measures it with Metro): sampled point-to-
// surface distances in both directions, relative to the bounding-box diagonal of the
// reference.
#pragma once

#include <cstdint>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct DeviationOptions {
  /// Random area-weighted points sampled on each surface, besides every vertex and face
  /// centroid. Count, [0, 10^7], default 100000.
  int samples = 100000;
  std::uint64_t seed = 1;  ///< of the random samples (any value), default 1
};

struct Deviation {
  /// Mean distance of the area-weighted random samples, the larger of the two directions.
  /// Fraction of the reference's bounding-box diagonal.
  double mean_relative = 0.0;
  /// Largest distance of any sample (vertices and centroids included), both directions.
  /// Fraction of the diagonal.
  double max_relative = 0.0;
  double diagonal = 0.0;  ///< of the reference, model units
};

/// Deviation of `surface` from `reference` (both closed meshes, any connectivity).
Deviation surface_deviation(const Mesh& surface, const Mesh& reference,
                            const DeviationOptions& options = {});

}  // namespace hfb
