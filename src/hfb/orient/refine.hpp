// Local refinement of the orientation stage: Nelder-Mead over all three degrees of freedom
// of a rotation, and an exact snap of nearly axis-aligned normals onto their axes.
#pragma once

#include <Eigen/Core>

#include "hfb/orient/normal_set.hpp"

namespace hfb {

struct LocalMinimum {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double objective = 0.0;
  int evaluations = 0;
};

/// Minimises the alignment objective of `normals` over rotations exp([w]x) * start, w a
/// rotation vector (radians), from w = 0 with an initial simplex of `step` radians; stops when
/// the simplex is within `tolerance` radians or after `max_evaluations` evaluations.
LocalMinimum local_minimum(const NormalSet& normals, const Eigen::Matrix3d& start, double step,
                           double tolerance, int max_evaluations);

/// The rotation Q * rotation that puts the normals within `angle` radians of an axis (after
/// `rotation`) best onto those axes, in the area-weighted least-squares sense (Wahba's
/// problem, solved by SVD): for a model whose faces lie on a few orthogonal planes this is the
/// exact alignment, which a derivative-free search approaches only slowly at the objective's
/// kink. Normals are weighted by area; a tiny pull towards Q = identity fixes the rotation
/// when those normals do not determine it (all on one axis, for instance).
Eigen::Matrix3d snap_to_axes(const NormalSet& normals, const Eigen::Matrix3d& rotation,
                             double angle);

}  // namespace hfb
