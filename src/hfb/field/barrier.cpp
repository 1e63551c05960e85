#include "hfb/field/barrier.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace hfb {

BarrierValue seed_barrier(double x, double t) {
  assert(t > 0.0);
  if (x <= 0.0) return {std::numeric_limits<double>::infinity(), 0.0};
  if (x >= t) return {};
  // g(x) = 1 - (1 - x/t)^3, g'(x) = 3 (1 - x/t)^2 / t.
  const double u = 1.0 - x / t;
  const double g = 1.0 - u * u * u;
  const double slope = 3.0 * u * u / t;
  return {1.0 / g - 1.0, -slope / (g * g)};
}

BarrierValue log_barrier(double x, double t) {
  assert(t > 0.0);
  if (x <= 0.0) return {std::numeric_limits<double>::infinity(), 0.0};
  if (x >= t) return {};
  return {-std::log(x / t) + x / t - 1.0, -1.0 / x + 1.0 / t};
}

}  // namespace hfb
