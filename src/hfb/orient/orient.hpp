// Stage 2 of the pipeline (paper 4.1, Initialization): the rotation that best aligns the
// surface normals with the coordinate axes, so that axis-aligned height-field blocks fit the
// model well. Minimises the area-weighted mean of ||R n_f||_1 over all three degrees of
// freedom, and also returns the best few distinct local minima (for trying several
// orientations downstream, Fig. 16).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct OrientOptions {
  /// Directions tried for the new vertical axis: a spherical Fibonacci (golden-ratio spiral)
  /// set on the upper hemisphere (the lower one repeats it up to a cube rotation).
  /// Count, 1..1000000; default 500 (about 6.4 degrees apart).
  int direction_samples = 500;
  /// Twists about the vertical axis tried per direction, evenly spaced in [0, 90) degrees (the
  /// objective repeats every 90 degrees of twist). Count, 1..3600; default 15 (6 degrees).
  int twist_samples = 15;
  /// Resolution of the normal binning for the global search: a cube map of 6 N^2 cells, each
  /// at most 90/N degrees wide. Cells per cube edge, 1..1024; default 16.
  int search_bins_per_edge = 16;
  /// Best global-search samples, pairwise at least min_separation_degrees apart, that are
  /// refined locally; the input's own frame is refined in addition. Count, 1..10000;
  /// default 12.
  int refinement_starts = 12;
  /// Resolution of the normal binning for the first local refinement of every start; 0 uses
  /// the exact objective. Cells per cube edge, 0..1024; default 32.
  int local_bins_per_edge = 32;
  /// Initial simplex size of the first local refinement (Nelder-Mead on a rotation vector).
  /// Degrees, (0, 45]; default 3 (half the spacing of the default search samples).
  double initial_step_degrees = 3.0;
  /// Initial simplex size of the final refinement on the exact objective, which polishes the
  /// best candidates. Degrees, (0, 45]; default 0.5.
  double polish_step_degrees = 0.5;
  /// Both refinements stop when all simplex vertices are within this of the best one.
  /// Degrees (per rotation-vector component), (0, 1]; default 1e-4.
  double tolerance_degrees = 1e-4;
  /// Objective evaluations per refinement, at most. Count, 10..1000000; default 1000.
  int max_evaluations = 1000;
  /// After polishing, normals within this angle of an axis are snapped exactly onto it (then
  /// within a tenth and a hundredth of it), kept only when the objective improves: makes
  /// planar-faced models exactly axis-aligned. Degrees, [0, 45]; 0 disables; default 1.
  double snap_degrees = 1.0;
  /// K: distinct local minima returned in OrientationResult::candidates (fewer when the search
  /// finds fewer). Count, 1..refinement_starts + 1; default 4.
  int candidate_count = 4;
  /// Orientations closer than this, modulo the 24 cube rotations, count as the same (for
  /// refinement starts and returned candidates). Degrees, [0, 60]; default 10.
  double min_separation_degrees = 10.0;
  /// The input's frame is returned as exactly the identity, keeping coordinates bit-exact,
  /// when its objective exceeds the best one by at most this fraction (and likewise replaces
  /// any candidate within min_separation_degrees of it). Relative, [0, 1] (1 always keeps the
  /// input's frame, the objective being below sqrt 3 < 2); default 1e-2: a turn that improves
  /// the alignment by under 1% is not worth leaving the frame the model was made in (on the
  /// shared models such turns of 0.5 to 9 degrees gained 1e-4 to 3e-3 and cost blocks).
  double identity_tolerance = 1e-2;
};

/// A proper rotation (det +1) to apply to the model, p' = R p, and its objective.
struct Orientation {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double objective = 1.0;
};

struct OrientationResult {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the best, = candidates[0]
  double objective_before = 1.0;                           ///< of the input's frame (identity)
  double objective_after = 1.0;                            ///< of `rotation`
  /// Up to candidate_count distinct local minima, best first. Each rotation is, of the 24
  /// equivalent ones, the one with the smallest rotation angle.
  std::vector<Orientation> candidates;
  int binned_evaluations = 0;  ///< Nelder-Mead evaluations on binned normals, all starts
  int exact_evaluations = 0;   ///< Nelder-Mead evaluations on the faces, all polished starts
};

/// Finds the best-aligning rotation. Deterministic, whatever the thread count. Throws
/// UsageError for options out of range and InputError when no face has a positive area.
OrientationResult orient(const Mesh& mesh, const OrientOptions& options = {});

/// The objective of paper 4.1 for `rotation`: sum_f A_f ||R n_f||_1 / sum_f A_f, in [1, sqrt 3];
/// exactly 1 for an axis-aligned model with R = identity. Throws InputError when no face has
/// a positive area.
double alignment_objective(const Mesh& mesh, const Eigen::Matrix3d& rotation);

}  // namespace hfb
