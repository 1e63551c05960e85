// The data the alignment objective of paper 4.1 needs: unit face normals with area weights,
// stored column-wise so that evaluating a rotation is a few vectorised array operations.
#pragma once

#include <Eigen/Core>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct NormalSet {
  Eigen::ArrayXd x, y, z;   ///< unit normals
  Eigen::ArrayXd weight;    ///< areas, model units squared
  double total_area = 0.0;  ///< area of the whole surface (the objective's denominator)

  [[nodiscard]] Eigen::Index size() const { return weight.size(); }
};

/// One entry per face with positive area, weighted by its area. Throws InputError when no
/// face has a positive area.
NormalSet face_normals(const Mesh& mesh);

/// The normals binned on a cube-map grid of 6 * bins_per_edge^2 cells, one entry per occupied
/// cell: the direction of the cell's summed area vectors, weighted by that sum's length. As
/// ||R n||_1 is linear in n while no coordinate of R n changes sign, this is exact for every
/// cell that no rotated coordinate plane crosses; only cells along the three planes (each at
/// most 90 / bins_per_edge degrees wide) contribute an error. Fast to evaluate.
NormalSet binned_normals(const NormalSet& normals, int bins_per_edge);

/// sum_f A_f ||R n_f||_1 / total_area: 1 when every normal lies on an axis, at most sqrt(3).
/// Summed in a fixed order, so the value is reproducible; exactly 1 for R = identity when
/// every normal is exactly on an axis.
double alignment_objective(const NormalSet& normals, const Eigen::Matrix3d& rotation);

}  // namespace hfb
