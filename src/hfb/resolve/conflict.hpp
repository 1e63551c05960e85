// The subtraction-order dependencies between boxes (paper 4.3): an edge b1 -> b2 when b2 minus
// b1, cut out of the solid, is not a valid height-field block along b2's direction, so b1 must
// not be subtracted from b2 (b2 is processed first).
#pragma once

#include <utility>
#include <vector>

#include "hfb/core/box_set_key.hpp"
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

/// conflicts() with each answer for boxes that overlap worked out once: overlap resolution
/// asks again about the same boxes after each split and in each order it tries. Not
/// thread-safe.
class ConflictCache {
 public:
  explicit ConflictCache(const MaterialProbe& material) : material_(material) {}

  /// conflicts(b1, b2, material).
  bool operator()(const PlacedBox& b1, const PlacedBox& b2);
  /// The same for each of these pairs of overlapping boxes, in their order; the answers not
  /// known yet are worked out in parallel.
  std::vector<char> of_pairs(const std::vector<std::pair<PlacedBox, PlacedBox>>& pairs);

 private:
  [[nodiscard]] static BoxSetKey key(const PlacedBox& b1, const PlacedBox& b2);
  const MaterialProbe& material_;
  BoxSetMemo<bool> known_;
};

/// Adjacency lists (sorted) of the conflict graph over `boxes`.
std::vector<std::vector<int>> conflict_graph(const std::vector<PlacedBox>& boxes,
                                             ConflictCache& conflicts);

/// `graph`, the conflict graph of some boxes, made the graph of `boxes`: those boxes with the
/// one at `removed` erased and boxes appended (from index graph.size() - 1 on), as a split
/// leaves them. Only the pairs with an appended box are tested, so that a split costs as many
/// tests as there are boxes rather than their square; the result is conflict_graph(boxes).
void replace_conflict_node(std::vector<std::vector<int>>& graph, int removed,
                           const std::vector<PlacedBox>& boxes, ConflictCache& conflicts);

}  // namespace hfb
