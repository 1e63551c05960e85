// Union-find over 0..n-1 with path halving; each set is represented by its smallest member,
// so the representatives do not depend on the order of the unions.
#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

namespace hfb {

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace hfb
