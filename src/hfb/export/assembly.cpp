#include "hfb/export/assembly.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <tbb/parallel_for.h>

#include "hfb/export/fabrication_pose.hpp"

namespace hfb {
namespace {

using Point2 = Eigen::Vector2d;
using Polygon = std::vector<Point2>;

// A triangle seen along +Z: its projection (counter-clockwise) and its plane's height.
struct Facet {
  std::array<Point2, 3> corner;
  Vec3 a;
  Vec3 normal;  // unit, normal.z() != 0
  Box box;      // of the three corners

  [[nodiscard]] double height_at(const Point2& p) const {
    return a.z() - (normal.x() * (p.x() - a.x()) + normal.y() * (p.y() - a.y())) / normal.z();
  }
};

double cross(const Point2& o, const Point2& p, const Point2& q) {
  return (p.x() - o.x()) * (q.y() - o.y()) - (p.y() - o.y()) * (q.x() - o.x());
}

// Facets of `mesh` turned so that `direction` is +Z; with `upward_only`, only those facing +Z.
// Vertical faces are left out: they have no area seen along Z.
std::vector<Facet> facets(const Mesh& mesh, const Eigen::Matrix3d& turn, bool upward_only) {
  std::vector<Facet> result;
  constexpr double vertical = 1e-12;  // |normal.z| below this: vertical (unit normal)
  for (const Triangle& f : mesh.faces) {
    const Vec3 a = turn * mesh.vertices[f[0]];
    const Vec3 b = turn * mesh.vertices[f[1]];
    const Vec3 c = turn * mesh.vertices[f[2]];
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() == 0.0) continue;
    const Vec3 unit = n.normalized();
    if (std::abs(unit.z()) < vertical || (upward_only && unit.z() < 0.0)) continue;
    Facet facet;
    facet.a = a;
    facet.normal = unit;
    facet.corner = {Point2(a.x(), a.y()), Point2(b.x(), b.y()), Point2(c.x(), c.y())};
    if (unit.z() < 0.0) std::swap(facet.corner[1], facet.corner[2]);
    for (const Vec3& p : {a, b, c}) facet.box.extend(p);
    result.push_back(facet);
  }
  return result;
}

// Sutherland-Hodgman: the part of convex `subject` inside the counter-clockwise triangle.
Polygon clip(Polygon subject, const std::array<Point2, 3>& triangle) {
  for (int e = 0; e < 3 && !subject.empty(); ++e) {
    const Point2& p = triangle[e];
    const Point2& q = triangle[(e + 1) % 3];
    Polygon kept;
    for (std::size_t i = 0; i < subject.size(); ++i) {
      const Point2& s = subject[i];
      const Point2& t = subject[(i + 1) % subject.size()];
      const double ds = cross(p, q, s);
      const double dt = cross(p, q, t);
      if (ds >= 0.0) kept.push_back(s);
      if ((ds >= 0.0) != (dt >= 0.0)) kept.push_back(s + (t - s) * (ds / (ds - dt)));
    }
    subject = std::move(kept);
  }
  return subject;
}

// Twice the area over the perimeter: the width of a polygon in the sense that a strip of
// width w and any length has about w.
double width(const Polygon& polygon) {
  double area = 0.0;
  double perimeter = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point2& p = polygon[i];
    const Point2& q = polygon[(i + 1) % polygon.size()];
    area += p.x() * q.y() - p.y() * q.x();
    perimeter += (q - p).norm();
  }
  return perimeter > 0.0 ? std::abs(area) / perimeter : 0.0;
}

// Whether `upper` rises more than `tolerance` above `lower` somewhere over their common
// projection (both heights are linear there, so the corners of the overlap decide).
bool rises_above(const Facet& upper, const Facet& lower, double tolerance) {
  if (upper.box.hi.z() <= lower.box.lo.z() + tolerance) return false;
  const Polygon overlap = clip({lower.corner.begin(), lower.corner.end()}, upper.corner);
  if (overlap.size() < 3 || width(overlap) <= tolerance) return false;
  return std::any_of(overlap.begin(), overlap.end(), [&](const Point2& p) {
    return upper.height_at(p) > lower.height_at(p) + tolerance;
  });
}

bool overlap_2d(const Box& a, const Box& b, double tolerance) {
  return a.lo.x() < b.hi.x() - tolerance && b.lo.x() < a.hi.x() - tolerance &&
         a.lo.y() < b.hi.y() - tolerance && b.lo.y() < a.hi.y() - tolerance;
}

// Facets bucketed on a uniform grid over their projections, to find the ones over a box.
class FacetGrid {
 public:
  explicit FacetGrid(std::vector<Facet> facets) : facets_(std::move(facets)) {
    for (const Facet& f : facets_) extent_.extend(f.box);
    cells_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(facets_.size()))));
    buckets_.resize(static_cast<std::size_t>(cells_) * cells_);
    for (int i = 0; i < static_cast<int>(facets_.size()); ++i) {
      const auto [x0, x1, y0, y1] = range(facets_[i].box);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) buckets_[x * cells_ + y].push_back(i);
    }
  }

  // Calls visit(facet) for facets whose bucket meets `box`, stopping when it returns true;
  // a facet may be visited more than once.
  template <typename Visit>
  bool any_near(const Box& box, Visit visit) const {
    if (facets_.empty()) return false;
    const auto [x0, x1, y0, y1] = range(box);
    for (int x = x0; x <= x1; ++x) {
      for (int y = y0; y <= y1; ++y) {
        for (int i : buckets_[x * cells_ + y]) {
          if (visit(facets_[i])) return true;
        }
      }
    }
    return false;
  }

  [[nodiscard]] const Box& extent() const { return extent_; }

 private:
  [[nodiscard]] std::array<int, 4> range(const Box& box) const {
    const auto cell = [&](double v, double lo, double hi) {
      const double t = hi > lo ? (v - lo) / (hi - lo) : 0.0;
      return std::clamp(static_cast<int>(std::floor(t * cells_)), 0, cells_ - 1);
    };
    return {cell(box.lo.x(), extent_.lo.x(), extent_.hi.x()),
            cell(box.hi.x(), extent_.lo.x(), extent_.hi.x()),
            cell(box.lo.y(), extent_.lo.y(), extent_.hi.y()),
            cell(box.hi.y(), extent_.lo.y(), extent_.hi.y())};
  }

  std::vector<Facet> facets_;
  Box extent_;
  int cells_ = 1;
  std::vector<std::vector<int>> buckets_;
};

std::vector<int> inverse_processing_order(const std::vector<Block>& blocks) {
  std::vector<int> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return blocks[a].order > blocks[b].order; });
  return order;
}

// [a][p]: a cannot slide in along -d (base first), or along +d (surface first), once p is in
// place; and per block the way fewer blocks are in (base first on ties), which orders them.
struct Blocking {
  std::vector<std::vector<bool>> base_first, surface_first, fewer;
};

Blocking blocking_pairs(const std::vector<Block>& blocks, double tolerance) {
  const std::size_t n = blocks.size();
  const std::vector<std::vector<bool>> none(n, std::vector<bool>(n, false));
  Blocking result{none, none, {}};
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t a) {
    const Direction d = blocks[a].direction;
    for (std::size_t p = 0; p < n; ++p) {
      if (a == p) continue;
      result.base_first[a][p] = blocks_insertion(blocks[a].mesh, d, blocks[p].mesh, tolerance);
      result.surface_first[a][p] =
          blocks_insertion(blocks[a].mesh, opposite(d), blocks[p].mesh, tolerance);
    }
  });
  const auto count = [](const std::vector<bool>& v) {
    return std::count(v.begin(), v.end(), true);
  };
  for (std::size_t a = 0; a < n; ++a) {
    const bool flip = count(result.surface_first[a]) < count(result.base_first[a]);
    result.fewer.push_back(flip ? result.surface_first[a] : result.base_first[a]);
  }
  return result;
}

// The blocks placed before each one of `sequence` that are in its way: base first when none
// is, else surface first when none is, else the way fewer are in (base first on ties).
std::vector<AssemblyStep> steps(const std::vector<int>& sequence, const std::vector<Block>& blocks,
                                const Blocking& blocking) {
  std::vector<AssemblyStep> result;
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const int a = sequence[k];
    std::vector<int> base_first, surface_first;
    for (std::size_t j = 0; j < k; ++j) {
      if (blocking.base_first[a][sequence[j]]) base_first.push_back(sequence[j]);
      if (blocking.surface_first[a][sequence[j]]) surface_first.push_back(sequence[j]);
    }
    const Direction d = blocks[a].direction;
    if (surface_first.size() < base_first.size()) {
      result.push_back({a, d, std::move(surface_first)});
    } else {
      result.push_back({a, opposite(d), std::move(base_first)});
    }
  }
  return result;
}

// Kahn's algorithm on "a before p when blocked[a][p]", always taking the free block that comes
// first in `preferred`; what a cycle holds back follows in `preferred` order.
std::vector<int> topological_order(const std::vector<int>& preferred,
                                   const std::vector<std::vector<bool>>& blocked) {
  const std::size_t n = preferred.size();
  std::vector<bool> placed(n, false);
  std::vector<int> order;
  const auto free = [&](int p) {
    for (std::size_t a = 0; a < n; ++a)
      if (!placed[a] && blocked[a][p]) return false;
    return true;
  };
  while (order.size() < n) {
    const auto next = std::find_if(preferred.begin(), preferred.end(),
                                   [&](int p) { return !placed[p] && free(p); });
    if (next == preferred.end()) break;
    placed[*next] = true;
    order.push_back(*next);
  }
  for (int p : preferred)
    if (!placed[p]) order.push_back(p);
  return order;
}

}  // namespace

bool blocks_insertion(const Mesh& moving, Direction direction, const Mesh& placed,
                      double tolerance) {
  // Nothing of `placed` on the far side of `moving`'s base, across d: nothing in the way.
  Box sweep = bounding_box(moving);
  const int axis = axis_of(direction);
  (sign_of(direction) > 0 ? sweep.hi : sweep.lo)[axis] = sign_of(direction) * 1e300;
  const Box other = bounding_box(placed);
  if (!(sweep.lo.array() < other.hi.array() - tolerance).all() ||
      !(other.lo.array() < sweep.hi.array() - tolerance).all())
    return false;
  const Eigen::Matrix3d turn = upright_turn(direction);
  const std::vector<Facet> lower = facets(moving, turn, true);
  const FacetGrid upper(facets(placed, turn, false));
  Box lower_extent;
  for (const Facet& f : lower) lower_extent.extend(f.box);
  if (lower.empty() || upper.extent().empty() ||
      !overlap_2d(lower_extent, upper.extent(), tolerance) ||
      upper.extent().hi.z() <= lower_extent.lo.z() + tolerance)
    return false;
  for (const Facet& g : lower) {
    const bool hit = upper.any_near(g.box, [&](const Facet& f) {
      return overlap_2d(f.box, g.box, tolerance) && rises_above(f, g, tolerance);
    });
    if (hit) return true;
  }
  return false;
}

bool AssemblyPlan::collision_free() const {
  return std::all_of(order.begin(), order.end(),
                     [](const AssemblyStep& s) { return s.blocked_by.empty(); });
}

AssemblyPlan plan_assembly(const std::vector<Block>& blocks, double tolerance) {
  const std::vector<int> preferred = inverse_processing_order(blocks);
  const Blocking blocking = blocking_pairs(blocks, tolerance);
  AssemblyPlan plan;
  plan.tolerance = tolerance;
  plan.inverse_processing = steps(preferred, blocks, blocking);
  plan.order = steps(topological_order(preferred, blocking.fewer), blocks, blocking);
  return plan;
}

}  // namespace hfb
