#include "hfb/grow/obstacles.hpp"

#include <algorithm>

#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>
#include <boost/container/small_vector.hpp>

namespace hfb {
namespace {

template <class FT>
using Point = std::array<FT, 3>;
template <class FT>
using Polygon = boost::container::small_vector<Point<FT>, 12>;

template <class FT>
Polygon<FT> to_polygon(const Corners& triangle) {
  Polygon<FT> polygon;
  for (const Vec3& c : triangle) polygon.push_back({FT(c.x()), FT(c.y()), FT(c.z())});
  return polygon;
}

// Sutherland-Hodgman against the closed half-space p[axis] >= value (keep_above) or
// p[axis] <= value. New vertices get their clipped coordinate set exactly.
template <class FT>
Polygon<FT> clip(const Polygon<FT>& polygon, int axis, double value, bool keep_above) {
  Polygon<FT> out;
  const FT plane(value);
  const auto inside = [&](const Point<FT>& p) {
    return keep_above ? static_cast<bool>(p[axis] >= plane) : static_cast<bool>(p[axis] <= plane);
  };
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point<FT>& a = polygon[i];
    const Point<FT>& b = polygon[(i + 1) % polygon.size()];
    const bool a_in = inside(a);
    if (a_in) out.push_back(a);
    if (a_in != inside(b)) {
      const FT t = (plane - a[axis]) / (b[axis] - a[axis]);
      Point<FT> q;
      for (int k = 0; k < 3; ++k) q[k] = a[k] + t * (b[k] - a[k]);
      q[axis] = plane;
      out.push_back(q);
    }
  }
  return out;
}

template <class FT>
Polygon<FT> clip_to_box(Polygon<FT> polygon, const Box& box) {
  for (int axis = 0; axis < 3 && !polygon.empty(); ++axis) {
    polygon = clip(polygon, axis, box.lo[axis], true);
    if (!polygon.empty()) polygon = clip(polygon, axis, box.hi[axis], false);
  }
  return polygon;
}

template <class FT>
bool lies_in_plane(const Polygon<FT>& polygon, int axis, double value) {
  const FT plane(value);
  return std::all_of(polygon.begin(), polygon.end(),
                     [&](const Point<FT>& p) { return static_cast<bool>(p[axis] == plane); });
}

// A convex set inside a closed box misses the open interior exactly when it lies in one of
// the box's faces.
template <class FT>
bool meets_open_box(const Corners& triangle, const Box& box) {
  const Polygon<FT> polygon = clip_to_box(to_polygon<FT>(triangle), box);
  if (polygon.empty()) return false;
  for (int axis = 0; axis < 3; ++axis) {
    if (lies_in_plane(polygon, axis, box.lo[axis]) || lies_in_plane(polygon, axis, box.hi[axis])) {
      return false;
    }
  }
  return true;
}

template <class FT>
bool meets_open_rectangle(const Corners& triangle, int axis, double value, const Box& rect) {
  Box slab = rect;
  slab.lo[axis] = slab.hi[axis] = value;
  const Polygon<FT> polygon = clip_to_box(to_polygon<FT>(triangle), slab);
  if (polygon.empty()) return false;
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    if (lies_in_plane(polygon, other, rect.lo[other]) ||
        lies_in_plane(polygon, other, rect.hi[other])) {
      return false;
    }
  }
  return true;
}

double lower_bound(const CGAL::Interval_nt<false>& x) {
  return x.inf();
}
double upper_bound(const CGAL::Interval_nt<false>& x) {
  return x.sup();
}
double lower_bound(const CGAL::Exact_rational& x) {
  return CGAL::to_interval(x).first;
}
double upper_bound(const CGAL::Exact_rational& x) {
  return CGAL::to_interval(x).second;
}

// The part of the triangle in the slab swept by the moving face; parts lying only in the
// slab's side planes (or, for a flat box, in the face's start plane) never enter the open
// interior and are ignored.
template <class FT>
std::optional<double> advance_limit(const Corners& triangle, const Box& box, int axis, int side,
                                    double bound) {
  const double start = side > 0 ? box.hi[axis] : box.lo[axis];
  Box slab = box;
  slab.lo[axis] = side > 0 ? start : bound;
  slab.hi[axis] = side > 0 ? bound : start;
  const Polygon<FT> polygon = clip_to_box(to_polygon<FT>(triangle), slab);
  if (polygon.empty()) return std::nullopt;
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    if (lies_in_plane(polygon, other, box.lo[other]) ||
        lies_in_plane(polygon, other, box.hi[other])) {
      return std::nullopt;
    }
  }
  if (box.lo[axis] == box.hi[axis] && lies_in_plane(polygon, axis, start)) return std::nullopt;
  double limit = bound;
  for (const Point<FT>& p : polygon) {
    limit =
        side > 0 ? std::min(limit, lower_bound(p[axis])) : std::max(limit, upper_bound(p[axis]));
  }
  // Rounding may not move the face inwards: the exact limit is never behind the start.
  return side > 0 ? std::max(limit, start) : std::min(limit, start);
}

// Runs `f` with interval arithmetic and again with exact rationals when an interval
// comparison is undecided.
template <class Result, class F>
Result filtered(F&& f) {
  {
    CGAL::Protect_FPU_rounding<true> upward;
    try {
      return f(CGAL::Interval_nt<false>());
    } catch (const CGAL::Uncertain_conversion_exception&) {
    }
  }
  return f(CGAL::Exact_rational());
}

Box corners_box(const Corners& c) {
  Box box;
  for (const Vec3& p : c) box.extend(p);
  return box;
}

// Whether something bounded by `b` can reach the open slab between the box's side planes.
bool overlaps_open_sides(const Box& b, const Box& box, int axis) {
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    if (!(b.lo[other] < box.hi[other] && b.hi[other] > box.lo[other])) return false;
  }
  return true;
}

}  // namespace

bool triangle_meets_open_box(const Corners& triangle, const Box& box) {
  return filtered<bool>([&](auto ft) { return meets_open_box<decltype(ft)>(triangle, box); });
}

bool triangle_meets_open_rectangle(const Corners& triangle, int axis, double value,
                                   const Box& rect) {
  return filtered<bool>(
      [&](auto ft) { return meets_open_rectangle<decltype(ft)>(triangle, axis, value, rect); });
}

std::optional<double> advance_limit(const Corners& triangle, const Box& box, int axis, int side,
                                    double bound) {
  return filtered<std::optional<double>>(
      [&](auto ft) { return advance_limit<decltype(ft)>(triangle, box, axis, side, bound); });
}

ObstacleSet::ObstacleSet(std::vector<Corners> obstacles) : obstacles_(std::move(obstacles)) {
  bounds_.reserve(obstacles_.size());
  for (const Corners& c : obstacles_) bounds_.push_back(corners_box(c));
  tree_ = BoxTree(bounds_);
}

bool ObstacleSet::meets_open_box(const Box& box) const {
  return meets_open_box(box, [](const Corners&) { return false; });
}

bool ObstacleSet::meets_open_box(const Box& box,
                                 const std::function<bool(const Corners&)>& excused) const {
  bool found = false;
  const auto open = [&](const Box& b) { return b.overlaps_interior(box); };
  tree_.traverse(open, [&](std::int32_t i) {
    found = bounds_[i].overlaps_interior(box) && !excused(obstacles_[i]) &&
            triangle_meets_open_box(obstacles_[i], box);
    return !found;
  });
  return found;
}

double ObstacleSet::advance_limit(const Box& box, int axis, int side, double bound) const {
  const double start = side > 0 ? box.hi[axis] : box.lo[axis];
  double best = bound;
  // Only what lies between the face and the best limit so far, inside the open sides.
  const auto reachable = [&](const Box& b) {
    if (!overlaps_open_sides(b, box, axis)) return false;
    return side > 0 ? (b.hi[axis] >= start && b.lo[axis] < best)
                    : (b.lo[axis] <= start && b.hi[axis] > best);
  };
  tree_.traverse(reachable, [&](std::int32_t i) {
    if (reachable(bounds_[i])) {
      // Clip to the full range, not to `best`, so each limit (and so the result) does not
      // depend on the traversal order.
      if (auto limit = hfb::advance_limit(obstacles_[i], box, axis, side, bound)) {
        best = side > 0 ? std::min(best, *limit) : std::max(best, *limit);
      }
    }
    return best != start;  // stop early: the face cannot move at all
  });
  return best;
}

}  // namespace hfb
