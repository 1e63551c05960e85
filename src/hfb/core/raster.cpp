#include "hfb/core/raster.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace hfb {

std::pair<double, double> row_interval(const Vec3& a, const Vec3& b, const Vec3& c, double y) {
  y = std::clamp(y, std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}));
  double first = std::numeric_limits<double>::infinity();
  double last = -first;
  const std::array<const Vec3*, 3> corner = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const Vec3& p = *corner[i];
    const Vec3& q = *corner[(i + 1) % 3];
    if (y < std::min(p.y(), q.y()) || y > std::max(p.y(), q.y())) continue;
    // A horizontal edge on the line counts whole; any other edge where the line crosses it.
    const double t = p.y() == q.y() ? 0.0 : (y - p.y()) / (q.y() - p.y());
    const double x = p.x() + t * (q.x() - p.x());
    first = std::min({first, x, p.y() == q.y() ? q.x() : x});
    last = std::max({last, x, p.y() == q.y() ? q.x() : x});
  }
  return {first, last};
}

}  // namespace hfb
