// Breaking a conflict b1 -> b2 by splitting b2 minus b1 into boxes along planes that contain
// b2's milling direction (paper 4.3, "Reduction to a DAG"): the pieces are sub-boxes of b2, so
// each is a valid height-field box, and none overlaps b1.
#pragma once

#include <vector>

#include "hfb/core/geometry.hpp"

namespace hfb {

/// The pieces of `b2` minus `b1`, cut by b1's side planes (those parallel to `d2`): the parts
/// of b2 beside b1's footprint, plus b2's column over that footprint above and below b1.
/// `first_axis` is the axis across `d2` cut first (it decides how the side parts are merged).
std::vector<Box> split_around(const Box& b2, const Box& b1, Direction d2, int first_axis);

/// The two pieces of `b2` on either side of the plane of b1's face that faces along `d2`
/// (assumed strictly inside b2): neither piece has that face in its interior, so the conflict
/// b1 -> b2 is gone. A cut across the milling direction: beyond the paper, which cuts only
/// along it, and fewer pieces.
std::vector<Box> split_across(const Box& b2, const Box& b1, Direction d2);

}  // namespace hfb
