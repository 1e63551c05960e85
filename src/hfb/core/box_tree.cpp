#include "hfb/core/box_tree.hpp"

#include <algorithm>
#include <numeric>

namespace hfb {
namespace {
constexpr std::int32_t leaf_size = 4;
}

BoxTree::BoxTree(const std::vector<Box>& boxes) {
  if (boxes.empty()) return;
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0);
  nodes_.reserve(2 * boxes.size() / leaf_size + 2);
  nodes_.emplace_back();
  build(boxes, 0, 0, static_cast<std::int32_t>(items_.size()));
}

void BoxTree::build(const std::vector<Box>& boxes, std::int32_t node, std::int32_t begin,
                    std::int32_t end) {
  Box bounds;
  for (std::int32_t i = begin; i < end; ++i) bounds.extend(boxes[items_[i]]);
  nodes_[node].bounds = bounds;
  nodes_[node].begin = begin;
  nodes_[node].end = end;
  if (end - begin <= leaf_size) return;
  // Split at the median centre along the longest axis; ties broken by item index so the
  // tree does not depend on the sort implementation.
  int axis = 0;
  bounds.extent().maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     const double ca = boxes[a].lo[axis] + boxes[a].hi[axis];
                     const double cb = boxes[b].lo[axis] + boxes[b].hi[axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  const auto children = static_cast<std::int32_t>(nodes_.size());
  nodes_[node].first_child = children;
  nodes_.emplace_back();
  nodes_.emplace_back();
  build(boxes, children, begin, mid);
  build(boxes, children + 1, mid, end);
}

}  // namespace hfb
