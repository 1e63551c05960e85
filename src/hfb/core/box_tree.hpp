// A bounding volume hierarchy over items with axis-aligned bounding boxes. Built once
// (median splits, deterministic), queried by visitors that decide which nodes to open.
#pragma once

#include <cstdint>
#include <vector>

#include "hfb/core/geometry.hpp"

namespace hfb {

class BoxTree {
 public:
  BoxTree() = default;
  /// Builds the tree over `boxes`; item i is the i-th box.
  explicit BoxTree(const std::vector<Box>& boxes);

  [[nodiscard]] bool empty() const { return nodes_.empty(); }

  /// Depth-first traversal. `open(node_box)` says whether to descend into a node;
  /// `visit(item)` is called for every item of an opened leaf and returns false to stop.
  template <class Open, class Visit>
  void traverse(Open&& open, Visit&& visit) const {
    if (nodes_.empty()) return;
    std::vector<std::int32_t> stack = {0};
    while (!stack.empty()) {
      const Node& node = nodes_[stack.back()];
      stack.pop_back();
      if (!open(node.bounds)) continue;
      if (node.count > 0) {
        for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
          if (!visit(items_[i])) return;
        }
      } else {
        stack.push_back(node.first + 1);
        stack.push_back(node.first);
      }
    }
  }

 private:
  struct Node {
    Box bounds;
    std::int32_t first = 0;  ///< first child (inner node) or first item index (leaf)
    std::int32_t count = 0;  ///< number of items for a leaf, 0 for an inner node
  };
  void build(const std::vector<Box>& boxes, std::int32_t node, std::int32_t begin,
             std::int32_t end);

  std::vector<Node> nodes_;
  std::vector<std::int32_t> items_;
};

}  // namespace hfb
