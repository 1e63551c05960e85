#include "hfb/grow/size_limits.hpp"

#include <algorithm>
#include <limits>

namespace hfb {

double SizeLimits::max_extent(const Box& box, int axis, Direction d) const {
  if (!chamber) return std::numeric_limits<double>::infinity();
  const int milling = axis_of(d);
  if (axis == milling) return chamber->z();
  const double small = std::min(chamber->x(), chamber->y());
  const double large = std::max(chamber->x(), chamber->y());
  const int other = 3 - milling - axis;
  // Once the other side is longer than the small side of the tray, this one must fit it.
  return box.extent()[other] > small ? small : large;
}

bool SizeLimits::admits(const Box& box, Direction d) const {
  if (!chamber) return true;
  const int milling = axis_of(d);
  const Vec3 e = box.extent();
  const double a = e[(milling + 1) % 3];
  const double b = e[(milling + 2) % 3];
  const bool fits_tray =
      (a <= chamber->x() && b <= chamber->y()) || (a <= chamber->y() && b <= chamber->x());
  return e[milling] <= chamber->z() && fits_tray;
}

}  // namespace hfb
