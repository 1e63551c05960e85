// Optional stage after resolve (paper 4.5): the decomposition was computed on a smoothed copy
// of the input; this stage puts the input's details back into the surface, as far as the
// blocks allow, before the blocks stage cuts it. It minimises ||L v - delta||^2 (uniform
// Laplacian, delta the input's differential coordinates) subject to:
//   - every vertex stays inside the cell of the region (box minus earlier boxes) that holds
//     it on the smoothed surface, so that it stays above that block's base;
//   - every face keeps n . d > min_facing |n| for the direction d of every region it can
//     reach, so that no face flips against a block's direction;
//   - the surface stays a closed solid without self-intersections.
// One surface is restored and then cut by all regions, so blocks that share a seam share the
// same restored vertices there and still fit together. docs/restore.md.
#pragma once

#include <vector>

#include "hfb/mesh/mesh.hpp"
#include "hfb/resolve/resolve.hpp"

namespace hfb {

struct RestoreOptions {
  /// Weight of ||v - v_input||^2 next to the Laplacian term: it fixes the Laplacian's null
  /// space (translations), so the unconstrained optimum is the input itself. Dimensionless,
  /// [1e-6, 1], default 1e-2.
  double anchor_weight = 1e-2;
  /// Smallest accepted cosine between a face's normal and the direction of a block it can
  /// reach (strict n . d > min_facing |n|). Dimensionless, [1e-9, 0.5], default 1e-6.
  double min_facing = 1e-6;
  /// Constrained Gauss-Seidel sweeps over the vertices that are not fully restored and their
  /// neighbours. Count, [0, 100000], default 200.
  int sweeps = 200;
  /// Rounds of pulling back the vertices of self-intersecting faces before they are put back
  /// on the smoothed surface. Count, [1, 100], default 8.
  int intersection_rounds = 8;
  /// Distance restored vertices keep from the planes of the regions they are not allowed to
  /// cross (vertices closer to them on the smoothed surface stay there). Fraction of the
  /// bounding-box diagonal, [1e-12, 1e-3], default 1e-7.
  double plane_margin = 1e-7;
  /// A vertex counts as fully restored when it is this close to its input position.
  /// Fraction of the bounding-box diagonal, [0, 1e-2], default 1e-6.
  double restored_tolerance = 1e-6;
};

/// Throws UsageError naming the first option outside its range.
void check_options(const RestoreOptions& options);

struct RestoreStats {
  int vertices = 0;
  int not_fully_restored = 0;    ///< vertices farther than restored_tolerance from the input
  int frozen_vertices = 0;       ///< kept on the smoothed surface from the start
  int intersecting_pairs = 0;    ///< face pairs found intersecting (summed over rounds)
  double energy_smoothed = 0.0;  ///< ||L v - delta||^2 on the smoothed surface, units^2
  double energy_restored = 0.0;  ///< and on the restored one
  [[nodiscard]] double not_restored_fraction() const {
    return vertices == 0 ? 0.0 : static_cast<double>(not_fully_restored) / vertices;
  }
};

struct RestoreResult {
  Mesh surface;  ///< the restored solid: the input's faces, restored positions
  /// Index into the processing order of the region each vertex belongs to; -1 when none.
  std::vector<int> vertex_region;
  RestoreStats stats;
};

/// Restores `detailed` (the input, milling frame) from `smoothed` (same connectivity, the
/// surface the boxes of `order` were computed for). `vertex_limits` (one per vertex, in
/// [0, 1], empty: all 1) scales how far each vertex may move towards the input; 0 keeps it on
/// the smoothed surface. Throws InputError when the connectivity
/// differs, UsageError for options out of range. Deterministic.
RestoreResult restore_details(const Mesh& detailed, const Mesh& smoothed,
                              const std::vector<ResolvedBox>& order, const RestoreOptions& options,
                              const std::vector<double>& vertex_limits = {});

}  // namespace hfb
