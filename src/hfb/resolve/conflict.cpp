#include "hfb/resolve/conflict.hpp"

#include <algorithm>
#include <cassert>

#include <tbb/parallel_for.h>

namespace hfb {

namespace {

// b1's face looking along b2's direction, as an axis and a coordinate.
std::pair<int, double> face_along(const PlacedBox& b1, const PlacedBox& b2) {
  const int axis = axis_of(b2.direction);
  return {axis, sign_of(b2.direction) > 0 ? b1.box.hi[axis] : b1.box.lo[axis]};
}

// The tests on the two boxes alone: whether only the material can still rule the conflict out.
bool may_conflict(const PlacedBox& b1, const PlacedBox& b2) {
  if (!b1.box.overlaps_interior(b2.box)) return false;
  const auto [axis, face] = face_along(b1, b2);
  if (!(b2.box.lo[axis] < face && face < b2.box.hi[axis])) return false;
  bool spans = true;
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    spans = spans && b1.box.lo[other] <= b2.box.lo[other] && b1.box.hi[other] >= b2.box.hi[other];
  }
  return !spans;
}

// The exact material test, for boxes that may conflict.
bool face_meets_material(const PlacedBox& b1, const PlacedBox& b2, const MaterialProbe& material) {
  const auto [axis, face] = face_along(b1, b2);
  return material.rectangle_meets_interior(axis, face, b1.box.intersection(b2.box));
}

}  // namespace

bool conflicts(const PlacedBox& b1, const PlacedBox& b2, const MaterialProbe& material) {
  return may_conflict(b1, b2) && face_meets_material(b1, b2, material);
}

BoxSetKey ConflictCache::key(const PlacedBox& b1, const PlacedBox& b2) {
  return box_set_key({static_cast<int>(b2.direction)}, b2.box, {b1.box});  // b1's does not matter
}

// Only the material test is remembered: the box tests cost less than a key.
bool ConflictCache::operator()(const PlacedBox& b1, const PlacedBox& b2) {
  if (!may_conflict(b1, b2)) return false;
  return remembered(known_, key(b1, b2), [&] { return face_meets_material(b1, b2, material_); });
}

std::vector<char> ConflictCache::of_pairs(
    const std::vector<std::pair<PlacedBox, PlacedBox>>& pairs) {
  std::vector<char> edges(pairs.size(), 0);
  std::vector<BoxSetKey> keys(pairs.size());
  std::vector<int> unknown;
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    if (!may_conflict(pairs[p].first, pairs[p].second)) continue;
    keys[p] = key(pairs[p].first, pairs[p].second);
    const auto found = known_.find(keys[p]);
    if (found == known_.end()) {
      unknown.push_back(p);
    } else {
      edges[p] = found->second ? 1 : 0;
    }
  }
  tbb::parallel_for(0, static_cast<int>(unknown.size()), [&](int u) {
    const auto& [b1, b2] = pairs[unknown[u]];
    edges[unknown[u]] = face_meets_material(b1, b2, material_) ? 1 : 0;
  });
  for (int p : unknown) known_.emplace(std::move(keys[p]), edges[p] != 0);
  return edges;
}

namespace {

// The pairs (i, j) of boxes whose interiors overlap, to be tested as edges i -> j.
class OverlappingPairs {
 public:
  explicit OverlappingPairs(const std::vector<PlacedBox>& boxes) : boxes_(boxes) {}

  void add_if_overlapping(int i, int j) {
    if (i == j || !boxes_[i].box.overlaps_interior(boxes_[j].box)) return;
    indices_.emplace_back(i, j);
    pairs_.emplace_back(boxes_[i], boxes_[j]);
  }

  // Appends the pairs that conflict to `graph`, in the order they were added.
  void append_edges(std::vector<std::vector<int>>& graph, ConflictCache& conflicts) const {
    const std::vector<char> edges = conflicts.of_pairs(pairs_);
    for (std::size_t p = 0; p < indices_.size(); ++p) {
      if (edges[p]) graph[indices_[p].first].push_back(indices_[p].second);
    }
  }

 private:
  const std::vector<PlacedBox>& boxes_;
  std::vector<std::pair<int, int>> indices_;
  std::vector<std::pair<PlacedBox, PlacedBox>> pairs_;
};

}  // namespace

std::vector<std::vector<int>> conflict_graph(const std::vector<PlacedBox>& boxes,
                                             ConflictCache& conflicts) {
  const int n = static_cast<int>(boxes.size());
  OverlappingPairs pairs(boxes);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) pairs.add_if_overlapping(i, j);
  }
  std::vector<std::vector<int>> graph(n);  // sorted: pairs listed by i, then j
  pairs.append_edges(graph, conflicts);
  return graph;
}

void replace_conflict_node(std::vector<std::vector<int>>& graph, int removed,
                           const std::vector<PlacedBox>& boxes, ConflictCache& conflicts) {
  assert(removed >= 0 && removed < static_cast<int>(graph.size()));
  graph.erase(graph.begin() + removed);
  for (std::vector<int>& out : graph) {
    std::erase(out, removed);
    for (int& v : out) v -= v > removed ? 1 : 0;  // the order is kept
  }
  const int kept = static_cast<int>(graph.size()), n = static_cast<int>(boxes.size());
  graph.resize(n);
  OverlappingPairs pairs(boxes);
  for (int i = kept; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      pairs.add_if_overlapping(i, j);
      if (j < kept) pairs.add_if_overlapping(j, i);
    }
  }
  // Appended boxes come last, so appending keeps every list sorted: a kept box's list gets
  // them in order, an appended box's list is filled in order of j.
  pairs.append_edges(graph, conflicts);
}

}  // namespace hfb
