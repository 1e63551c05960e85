#include "hfb/core/box_set_key.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

namespace hfb {
namespace {

std::array<double, 6> coordinates(const Box& b) {
  return {b.lo.x(), b.lo.y(), b.lo.z(), b.hi.x(), b.hi.y(), b.hi.z()};
}

}  // namespace

std::size_t BoxSetKeyHash::operator()(const BoxSetKey& key) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (double x : key.values) {
    h ^= std::bit_cast<std::uint64_t>(x) + 0x9e3779b97f4a7c15ULL + (h << 6U) + (h >> 2U);
  }
  return static_cast<std::size_t>(h);
}

BoxSetKey box_set_key(std::initializer_list<int> tags, const Box& box,
                      const std::vector<Box>& others) {
  std::vector<std::array<double, 6>> set;
  set.reserve(others.size());
  for (const Box& b : others) set.push_back(coordinates(b));
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  BoxSetKey key;
  key.values.reserve(tags.size() + 6 * (set.size() + 1));
  for (int tag : tags) key.values.push_back(tag);
  const std::array<double, 6> own = coordinates(box);
  key.values.insert(key.values.end(), own.begin(), own.end());
  for (const auto& b : set) key.values.insert(key.values.end(), b.begin(), b.end());
  for (double& x : key.values) x += 0.0;  // -0 + 0 is +0, whose bits hash as 0's
  return key;
}

}  // namespace hfb
