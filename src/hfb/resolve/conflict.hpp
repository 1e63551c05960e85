// The subtraction-order dependencies between boxes (paper 4.3): an edge b1 -> b2 when b2 minus
// b1, cut out of the solid, is not a valid height-field block along b2's direction, so b1 must
// not be subtracted from b2 (b2 is processed first).
#pragma once

#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/resolve/material.hpp"

namespace hfb {

/// A box with the direction it is milled along.
struct PlacedBox {
  Box box;
  Direction direction = Direction::pos_z;
};

/// Edge b1 -> b2: the face of b1 that faces along b2's direction lies strictly inside b2 and
/// meets the solid's material there, and b1 does not span b2 across that direction (when it
/// does, b2 minus b1 falls apart into two valid slabs).
bool conflicts(const PlacedBox& b1, const PlacedBox& b2, const MaterialProbe& material);

/// Adjacency lists (sorted) of the conflict graph over `boxes`.
std::vector<std::vector<int>> conflict_graph(const std::vector<PlacedBox>& boxes,
                                             const MaterialProbe& material);

}  // namespace hfb
