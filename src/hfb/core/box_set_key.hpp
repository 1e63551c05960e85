// A hashable key for a box with a set of other boxes and a few small integers (directions,
// axes): for remembering the answer of a function of them that is costly to work out.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <vector>

#include "hfb/core/geometry.hpp"

namespace hfb {

struct BoxSetKey {
  std::vector<double> values;
  bool operator==(const BoxSetKey& other) const = default;
};

struct BoxSetKeyHash {
  std::size_t operator()(const BoxSetKey& key) const;
};

/// The key of `tags`, `box` and the set `others` (their order and repeats ignored). Equal
/// coordinates give equal keys (-0 is taken as 0).
BoxSetKey box_set_key(std::initializer_list<int> tags, const Box& box,
                      const std::vector<Box>& others);

}  // namespace hfb
