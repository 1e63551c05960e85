#include "hfb/resolve/split.hpp"

#include <algorithm>
#include <cassert>

namespace hfb {
namespace {

// Cuts the parts of `region` outside b1's range along `axis` off into `pieces` and narrows
// `region` to that range.
void cut_outside(Box& region, const Box& b1, int axis, std::vector<Box>& pieces) {
  if (region.lo[axis] < b1.lo[axis]) {
    Box below = region;
    below.hi[axis] = b1.lo[axis];
    pieces.push_back(below);
    region.lo[axis] = b1.lo[axis];
  }
  if (b1.hi[axis] < region.hi[axis]) {
    Box above = region;
    above.lo[axis] = b1.hi[axis];
    pieces.push_back(above);
    region.hi[axis] = b1.hi[axis];
  }
}

}  // namespace

std::vector<Box> split_around(const Box& b2, const Box& b1, Direction d2, int first_axis) {
  const int milling = axis_of(d2);
  assert(first_axis != milling);
  const int second_axis = 3 - milling - first_axis;
  std::vector<Box> pieces;
  Box column = b2;
  cut_outside(column, b1, first_axis, pieces);
  cut_outside(column, b1, second_axis, pieces);
  // What is left is b2's column over b1's footprint: keep it above and below b1.
  cut_outside(column, b1, milling, pieces);
  return pieces;
}

std::vector<Box> split_across(const Box& b2, const Box& b1, Direction d2) {
  const int axis = axis_of(d2);
  const double face = sign_of(d2) > 0 ? b1.hi[axis] : b1.lo[axis];
  assert(b2.lo[axis] < face && face < b2.hi[axis]);
  Box below = b2, above = b2;
  below.hi[axis] = face;
  above.lo[axis] = face;
  return {below, above};
}

}  // namespace hfb
