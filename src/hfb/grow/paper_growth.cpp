#include "hfb/grow/paper_growth.hpp"

#include <cmath>
#include <limits>

#include "hfb/core/error.hpp"
#include "hfb/field/barrier.hpp"

namespace hfb {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;  ///< (lo.x, lo.y, lo.z, hi.x, hi.y, hi.z)
using Matrix6 = Eigen::Matrix<double, 6, 6>;

constexpr double infinity = std::numeric_limits<double>::infinity();

// The objective of eq. 1 in grid coordinates: E(b), the seed barrier on every face, and a
// log barrier on the slack of every finite extent limit.
class BoxObjective {
 public:
  BoxObjective(const DirectionField& field, const Vec3& seed_lo, const Vec3& seed_hi,
               const Vec3& max_extent, double barrier_width)
      : field_(field),
        seed_lo_(seed_lo),
        seed_hi_(seed_hi),
        max_extent_(max_extent),
        t_(barrier_width) {}

  // +infinity when a constraint is violated; the gradient is then left unset.
  double operator()(const Vector6& b, Vector6* gradient) const {
    double barriers = 0.0;
    Vector6 barrier_gradient = Vector6::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      const BarrierValue below = seed_barrier(seed_lo_[axis] - b[axis], t_);
      const BarrierValue above = seed_barrier(b[3 + axis] - seed_hi_[axis], t_);
      barriers += below.value + above.value;
      barrier_gradient[axis] -= below.derivative;
      barrier_gradient[3 + axis] += above.derivative;
      if (std::isfinite(max_extent_[axis])) {
        const BarrierValue size = log_barrier(max_extent_[axis] - (b[3 + axis] - b[axis]), t_);
        barriers += size.value;
        barrier_gradient[axis] += size.derivative;
        barrier_gradient[3 + axis] -= size.derivative;
      }
    }
    if (!std::isfinite(barriers)) return infinity;
    const Vec3 lo = b.head<3>(), hi = b.tail<3>();
    if (gradient == nullptr) return field_.energy(lo, hi) + barriers;
    DirectionField::Gradient energy_gradient;
    const double energy = field_.energy(lo, hi, energy_gradient);
    *gradient = energy_gradient + barrier_gradient;
    return energy + barriers;
  }

 private:
  const DirectionField& field_;
  Vec3 seed_lo_, seed_hi_;
  Vec3 max_extent_;  ///< grid cells; infinite when unlimited
  double t_;
};

// Extent limits per axis (model units) for the linear constraints of eq. 1. The chamber's
// either-way-round rule is not linear: fix the lateral assignment by the seed's shape.
Vec3 extent_limits(const Box& seed, Direction d, const SizeLimits& limits) {
  Vec3 caps = Vec3::Constant(infinity);
  if (!limits.chamber) return caps;
  const int a = axis_of(d);
  const int u = (a + 1) % 3, v = (a + 2) % 3;
  const double large = std::max(limits.chamber->x(), limits.chamber->y());
  const double small = std::min(limits.chamber->x(), limits.chamber->y());
  const bool u_longer = seed.extent()[u] >= seed.extent()[v];
  caps[a] = limits.chamber->z();
  caps[u] = u_longer ? large : small;
  caps[v] = u_longer ? small : large;
  return caps;
}

struct Minimum {
  Vector6 box;
  int iterations = 0;
};

// BFGS on the inverse Hessian, starting from the identity, with a bisection (step-halving)
// line search that rejects infinite energies and insists on sufficient decrease. Stops when
// an iteration changes the energy by less than `tolerance`, when no step decreases it, or
// after `max_iterations`.
Minimum minimise(const BoxObjective& objective, Vector6 b, const PaperGrowthOptions& options) {
  Minimum result{b, 0};
  Vector6 g;
  double energy = objective(b, &g);
  if (!std::isfinite(energy)) return result;
  Matrix6 inverse_hessian = Matrix6::Identity();
  constexpr double sufficient_decrease = 1e-4;
  constexpr int max_halvings = 60;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Vector6 direction = -inverse_hessian * g;
    double slope = g.dot(direction);
    if (!(slope < 0.0)) {  // the update lost positive definiteness: restart from steepest descent
      inverse_hessian.setIdentity();
      direction = -g;
      slope = -g.squaredNorm();
    }
    if (!(slope < 0.0)) break;  // stationary
    double step = 1.0;
    double next_energy = infinity;
    Vector6 next;
    for (int halving = 0; halving < max_halvings; ++halving, step *= 0.5) {
      next = b + step * direction;
      next_energy = objective(next, nullptr);
      if (std::isfinite(next_energy) &&
          next_energy <= energy + sufficient_decrease * step * slope) {
        break;
      }
      next_energy = infinity;
    }
    if (!std::isfinite(next_energy)) break;  // no step decreases the energy
    Vector6 next_g;
    next_energy = objective(next, &next_g);
    const Vector6 s = next - b, y = next_g - g;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      const double rho = 1.0 / sy;
      const Matrix6 left = Matrix6::Identity() - rho * s * y.transpose();
      inverse_hessian = left * inverse_hessian * left.transpose() + rho * s * s.transpose();
    }
    const double change = energy - next_energy;
    b = next;
    g = next_g;
    energy = next_energy;
    result = {b, iteration + 1};
    if (change < options.energy_tolerance) break;
  }
  return result;
}

void check(const PaperGrowthOptions& options) {
  if (options.max_iterations < 1 || options.max_iterations > 100000) {
    throw UsageError("paper growth: max_iterations must be 1..100000, got " +
                     std::to_string(options.max_iterations));
  }
  if (!(options.energy_tolerance > 0.0)) {
    throw UsageError("paper growth: energy_tolerance must be > 0 (cell volumes), got " +
                     std::to_string(options.energy_tolerance));
  }
  if (!(options.barrier_width > 0.0 && options.barrier_width <= 1.0)) {
    throw UsageError("paper growth: barrier_width must be in (0, 1] grid cells, got " +
                     std::to_string(options.barrier_width));
  }
}

}  // namespace

Box minimise_box_energy(const Box& seed, Direction d, const FieldSet& fields,
                        const SizeLimits& limits, const PaperGrowthOptions& options,
                        int* iterations) {
  check(options);
  const Grid& grid = fields.grid;
  const double t = options.barrier_width;
  const Vec3 seed_lo = grid.to_grid(seed.lo), seed_hi = grid.to_grid(seed.hi);
  const BoxObjective objective(fields[d], seed_lo, seed_hi,
                               extent_limits(seed, d, limits) / grid.spacing(), t);
  Vector6 start;
  start << seed_lo - Vec3::Constant(0.5 * t), seed_hi + Vec3::Constant(0.5 * t);
  const Minimum minimum = minimise(objective, start, options);
  if (iterations != nullptr) *iterations = minimum.iterations;
  Box box{grid.to_model(minimum.box.head<3>()), grid.to_model(minimum.box.tail<3>())};
  box = box.intersection(limits.domain);
  // The barrier kept the seed strictly inside in grid coordinates; make it exact in model
  // units, whatever the rounding of the conversion.
  box.extend(seed);
  return box;
}

PaperGrowthResult grow_paper(const Box& seed, Direction d, const FieldSet& fields,
                             const ObstacleSet& obstacles, const SizeLimits& limits,
                             const PaperGrowthOptions& options,
                             const ExactGrowthOptions& shrink_options) {
  PaperGrowthResult result;
  const Box grown = minimise_box_energy(seed, d, fields, limits, options, &result.iterations);
  if (!obstacles.meets_open_box(grown) && limits.admits(grown, d)) {
    result.box = grown;
    return result;
  }
  result.box = shrink_to_valid(seed, grown, d, obstacles, limits, shrink_options);
  result.shrunk = true;
  return result;
}

}  // namespace hfb
