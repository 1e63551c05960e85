// Derivative-free local minimisation in three variables (Nelder-Mead simplex, standard
// coefficients). Suits the alignment objective, which has kinks wherever a normal crosses a
// coordinate plane.
#pragma once

#include <functional>

#include <Eigen/Core>

namespace hfb {

struct NelderMeadResult {
  Eigen::Vector3d point;
  double value = 0.0;
  int evaluations = 0;
};

/// Minimises f from `start` with an initial simplex of edge `step` along each axis. Stops when
/// every vertex lies within `tolerance` (max norm, units of the variables) of the best one, or
/// after `max_evaluations` evaluations of f. Deterministic.
NelderMeadResult nelder_mead(const std::function<double(const Eigen::Vector3d&)>& f,
                             const Eigen::Vector3d& start, double step, double tolerance,
                             int max_evaluations);

}  // namespace hfb
