#include "hfb/resolve/conflict.hpp"

#include <tbb/parallel_for.h>

namespace hfb {

bool conflicts(const PlacedBox& b1, const PlacedBox& b2, const MaterialProbe& material) {
  if (!b1.box.overlaps_interior(b2.box)) return false;
  const Direction d = b2.direction;
  const int axis = axis_of(d);
  const double face = sign_of(d) > 0 ? b1.box.hi[axis] : b1.box.lo[axis];
  if (!(b2.box.lo[axis] < face && face < b2.box.hi[axis])) return false;
  bool spans = true;
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    spans = spans && b1.box.lo[other] <= b2.box.lo[other] && b1.box.hi[other] >= b2.box.hi[other];
  }
  if (spans) return false;
  return material.rectangle_meets_interior(axis, face, b1.box.intersection(b2.box));
}

std::vector<std::vector<int>> conflict_graph(const std::vector<PlacedBox>& boxes,
                                             const MaterialProbe& material) {
  const int n = static_cast<int>(boxes.size());
  std::vector<std::vector<char>> edge(n, std::vector<char>(n, 0));
  tbb::parallel_for(0, n, [&](int i) {
    for (int j = 0; j < n; ++j) edge[i][j] = i != j && conflicts(boxes[i], boxes[j], material);
  });
  std::vector<std::vector<int>> graph(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (edge[i][j]) graph[i].push_back(j);
    }
  }
  return graph;
}

}  // namespace hfb
