// Barrier terms added to the box energy during growth (paper eq. 1 and Appendix A). Each
// acts on a clearance x (how far a constraint is from being violated, in grid cells) and is 0
// once x >= t, so it does not bias a box that is clear of its constraints.
#pragma once

namespace hfb {

struct BarrierValue {
  double value = 0.0;       ///< +infinity when the constraint is violated (x <= 0)
  double derivative = 0.0;  ///< d value / dx (0 when infinite)
};

/// The seed-containment barrier of Appendix A on x = distance from a box face to the seed
/// (outwards): 1/g(x) - 1 for 0 < x < t with g(x) = x^3/t^3 - 3x^2/t^2 + 3x/t. The shift by
/// -1 (as in the reference) makes it continuous at t, where its slope is 0 too. t > 0.
BarrierValue seed_barrier(double x, double t);

/// A logarithmic barrier on the slack x of a linear constraint (paper eq. 1: the size limits),
/// clipped to 0 at t and C1 there: -ln(x/t) + x/t - 1 for 0 < x < t. t > 0.
BarrierValue log_barrier(double x, double t);

}  // namespace hfb
