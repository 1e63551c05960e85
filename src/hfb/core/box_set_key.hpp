// A hashable key for a box with a set of other boxes and a few small integers (directions,
// axes): for remembering the answer of a function of them that is costly to work out.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <unordered_map>
#include <utility>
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

/// Answers remembered by key.
template <class Value>
using BoxSetMemo = std::unordered_map<BoxSetKey, Value, BoxSetKeyHash>;

/// The answer remembered for `key`, else `compute()`, remembered. The reference stays valid
/// while the memo lives.
template <class Value, class Compute>
const Value& remembered(BoxSetMemo<Value>& memo, BoxSetKey key, const Compute& compute) {
  const auto found = memo.find(key);
  if (found != memo.end()) return found->second;
  return memo.emplace(std::move(key), compute()).first->second;
}

}  // namespace hfb
