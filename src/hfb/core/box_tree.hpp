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
    traverse([&](const Box& bounds) { return open(bounds) ? NodeTest::open : NodeTest::skip; },
             visit, [](std::int32_t) {});
  }

  /// What a traversal does with a node.
  enum class NodeTest {
    skip,  ///< none of its items
    open,  ///< descend; the items of a leaf go to `visit`
    take,  ///< every item below it goes to `take`, without further tests
  };

  /// Depth-first traversal that can take whole subtrees: `test(node_box)` returns a NodeTest;
  /// `visit(item)` returns false to stop the traversal; `take(item)` cannot stop it.
  template <class Test, class Visit, class Take>
  void traverse(Test&& test, Visit&& visit, Take&& take) const {
    if (nodes_.empty()) return;
    std::vector<std::int32_t> stack = {0};
    while (!stack.empty()) {
      const Node& node = nodes_[stack.back()];
      stack.pop_back();
      const NodeTest action = test(node.bounds);
      if (action == NodeTest::skip) continue;
      if (action == NodeTest::take) {
        for (std::int32_t i = node.begin; i < node.end; ++i) take(items_[i]);
      } else if (node.first_child < 0) {
        for (std::int32_t i = node.begin; i < node.end; ++i) {
          if (!visit(items_[i])) return;
        }
      } else {
        stack.push_back(node.first_child + 1);
        stack.push_back(node.first_child);
      }
    }
  }

 private:
  struct Node {
    Box bounds;
    std::int32_t begin = 0;  ///< the items below the node: items_[begin, end)
    std::int32_t end = 0;
    std::int32_t first_child = -1;  ///< the first of two children; -1 for a leaf
  };
  void build(const std::vector<Box>& boxes, std::int32_t node, std::int32_t begin,
             std::int32_t end);

  std::vector<Node> nodes_;
  std::vector<std::int32_t> items_;
};

}  // namespace hfb
