// Exact proof that two blocks' interiors are disjoint, by axis-aligned planes, without
// constructing anything: only exact predicates on the stored doubles. The argument is in
// docs/validate.md ("Overlap", the plane filter).
#include <algorithm>
#include <limits>
#include <map>
#include <vector>

#include <CGAL/Side_of_triangle_mesh.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb {
namespace {

using Point2 = cgal::Epick::Point_2;
using Point3 = cgal::Epick::Point_3;

/// The open interior of `box` has no point (some side is not longer than zero).
bool interior_empty(const Box& box) {
  return !(box.lo.array() < box.hi.array()).all();
}

Point2 projected(const Vec3& p, int dropped_axis) {
  return {p[(dropped_axis + 1) % 3], p[(dropped_axis + 2) % 3]};
}

/// Closed, non-degenerate triangle against the open interior of `box`, by the separating
/// axis theorem with weak separation: the box normals (done by the caller's bounding-box
/// test), the triangle's normal, and the cross products of the box's axes with the
/// triangle's edges, which are the 2D edge normals of the triangle projected along an axis.
/// Every test is an exact orientation predicate on the stored doubles.
bool triangle_meets_open_box(const std::array<Vec3, 3>& t, const Box& box) {
  std::array<Point3, 8> corners;
  for (int c = 0; c < 8; ++c) {
    corners[c] = Point3((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                        (c & 4) ? box.hi.z() : box.lo.z());
  }
  const Point3 p(t[0].x(), t[0].y(), t[0].z());
  const Point3 q(t[1].x(), t[1].y(), t[1].z());
  const Point3 r(t[2].x(), t[2].y(), t[2].z());
  if (CGAL::collinear(p, q, r)) return true;  // no plane of its own: unproven, as if met
  bool any_above = false;
  bool any_below = false;
  for (const Point3& corner : corners) {
    const CGAL::Orientation side = CGAL::orientation(p, q, r, corner);
    any_above = any_above || side == CGAL::POSITIVE;
    any_below = any_below || side == CGAL::NEGATIVE;
  }
  if (!(any_above && any_below)) return false;  // the box lies on one closed side of the plane

  for (int axis = 0; axis < 3; ++axis) {
    std::array<Point2, 4> rectangle;
    for (int c = 0; c < 4; ++c) {
      Vec3 corner = box.lo;
      corner[(axis + 1) % 3] = (c & 1) ? box.hi[(axis + 1) % 3] : box.lo[(axis + 1) % 3];
      corner[(axis + 2) % 3] = (c & 2) ? box.hi[(axis + 2) % 3] : box.lo[(axis + 2) % 3];
      rectangle[c] = projected(corner, axis);
    }
    for (int e = 0; e < 3; ++e) {
      const Point2 a = projected(t[e], axis);
      const Point2 b = projected(t[(e + 1) % 3], axis);
      if (a == b) continue;  // this edge runs along the axis: no separating direction
      const CGAL::Orientation third = CGAL::orientation(a, b, projected(t[(e + 2) % 3], axis));
      bool rectangle_left = false;
      bool rectangle_right = false;
      for (const Point2& corner : rectangle) {
        const CGAL::Orientation side = CGAL::orientation(a, b, corner);
        rectangle_left = rectangle_left || side == CGAL::LEFT_TURN;
        rectangle_right = rectangle_right || side == CGAL::RIGHT_TURN;
      }
      // Separated when the triangle's projection lies on one closed side of the edge's line
      // and the rectangle on the other.
      if (third != CGAL::RIGHT_TURN && !rectangle_left) return false;
      if (third != CGAL::LEFT_TURN && !rectangle_right) return false;
    }
  }
  return true;
}

/// 64 ulps of the largest coordinate of the two boxes: well above what rounding a rotation
/// back and forth moves a vertex, far below any real overlap.
double rounding_noise(const Box& a, const Box& b) {
  const double largest = std::max({a.lo.cwiseAbs().maxCoeff(), a.hi.cwiseAbs().maxCoeff(),
                                   b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()});
  return 64.0 * std::numeric_limits<double>::epsilon() * largest;
}

Box shrunk(const Box& box, double by) {
  Box inner = box;
  inner.lo.array() += by;
  inner.hi.array() -= by;
  return inner;
}

/// The part of `box` within `t` of its boundary, as slabs with disjoint interiors, clipped to
/// `within` (the whole box, clipped, when it is thinner than 2t).
std::vector<Box> boundary_slabs(const Box& box, double t, const Box& within) {
  const Box inner = shrunk(box, t);
  if (interior_empty(inner)) return {box.intersection(within)};
  std::vector<Box> slabs;
  Box rest = box;  // what is left once the slabs of the earlier axes are taken
  for (int axis = 0; axis < 3; ++axis) {
    Box low = rest;
    Box high = rest;
    low.hi[axis] = inner.lo[axis];
    high.lo[axis] = inner.hi[axis];
    rest.lo[axis] = inner.lo[axis];
    rest.hi[axis] = inner.hi[axis];
    for (const Box& slab : {low, high}) {
      const Box clipped = slab.intersection(within);
      if (!interior_empty(clipped)) slabs.push_back(clipped);
    }
  }
  return slabs;
}

/// A closed, outward, manifold, self-intersection-free block, asked whether its interior
/// meets open boxes.
class BlockProbe {
 public:
  BlockProbe(const BlockProbe&) = delete;  // refers to its own members
  BlockProbe& operator=(const BlockProbe&) = delete;
  explicit BlockProbe(const Mesh& mesh)
      : mesh_(mesh), surface_(cgal::to_surface_mesh<cgal::InexactMesh>(mesh)), side_(surface_) {
    face_boxes_.reserve(mesh.faces.size());
    for (const Triangle& f : mesh.faces) {
      Box b;
      for (int v : f) b.extend(mesh.vertices[v]);
      face_boxes_.push_back(b);
    }
  }

  /// True when the block's interior misses the open interior of `box` (exact). The block's
  /// surface is the boundary of its interior, so a surface point in the open box means
  /// interior points in it; with no surface point in it, the box (connected) lies wholly
  /// inside or wholly outside, which one point decides.
  [[nodiscard]] bool interior_misses(const Box& box) const {
    if (interior_empty(box)) return true;
    for (std::size_t f = 0; f < mesh_.faces.size(); ++f) {
      if (!face_boxes_[f].overlaps_interior(box)) continue;
      const Triangle& t = mesh_.faces[f];
      if (triangle_meets_open_box(
              {mesh_.vertices[t[0]], mesh_.vertices[t[1]], mesh_.vertices[t[2]]}, box)) {
        return false;
      }
    }
    const Vec3 middle = 0.5 * (box.lo + box.hi);
    // Sides one ulp long hold no double inside: unproven.
    if (!((box.lo.array() < middle.array()).all() && (middle.array() < box.hi.array()).all())) {
      return false;
    }
    return side_(Point3(middle.x(), middle.y(), middle.z())) == CGAL::ON_UNBOUNDED_SIDE;
  }

 private:
  const Mesh& mesh_;
  std::vector<Box> face_boxes_;
  cgal::InexactMesh surface_;
  CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick> side_;
};

/// The proof search for one pair: candidate plane positions are the blocks' vertex
/// coordinates (contact planes carry many of both).
class Separation {
 public:
  Separation(const Mesh& a, const Mesh& b) : a_(a), b_(b) {
    for (int axis = 0; axis < 3; ++axis) {
      std::map<double, std::array<int, 2>> counts;
      for (const Vec3& p : a.vertices) ++counts[p[axis]][0];
      for (const Vec3& p : b.vertices) ++counts[p[axis]][1];
      for (const auto& [value, count] : counts) {
        coordinates_[axis].push_back(value);
        shared_[axis].push_back(std::min(count[0], count[1]));
      }
    }
  }

  /// Appends to `leaves` boxes with disjoint interiors, inside `region`, whose union holds
  /// every common interior point of the blocks in `region`'s interior; `depth` more splits.
  void unresolved(Box region, int depth, std::vector<Box>& leaves) const {
    if (!tighten(region)) return;
    if (depth == 0) {
      leaves.push_back(region);
      return;
    }
    // Prefer a plane beyond which one side is proven at once: the other side is all that
    // remains, split further.
    const auto candidates = split_candidates(region);
    for (const auto& [axis, value] : candidates) {
      Box below = region;
      Box above = region;
      below.hi[axis] = value;
      above.lo[axis] = value;
      if (!tighten(below)) return unresolved(above, depth - 1, leaves);
      if (!tighten(above)) return unresolved(below, depth - 1, leaves);
    }
    int axis = 0;
    region.extent().maxCoeff(&axis);
    const double value =
        candidates.empty() ? 0.5 * (region.lo[axis] + region.hi[axis]) : candidates.front().second;
    const int split_axis = candidates.empty() ? axis : candidates.front().first;
    Box below = region;
    Box above = region;
    below.hi[split_axis] = value;
    above.lo[split_axis] = value;
    if (!(region.lo[split_axis] < value && value < region.hi[split_axis])) {
      leaves.push_back(region);
      return;
    }
    unresolved(below, depth - 1, leaves);
    unresolved(above, depth - 1, leaves);
  }

  /// Block a's (b's) interior misses the open `box`.
  [[nodiscard]] bool a_misses(const Box& box) const { return a_.interior_misses(box); }
  [[nodiscard]] bool b_misses(const Box& box) const { return b_.interior_misses(box); }

  /// Shrinks `region` to a box still holding every common interior point of the blocks in
  /// it; false when there are none (proven).
  bool tighten(Box& region) const {
    for (;;) {
      if (a_.interior_misses(region) || b_.interior_misses(region)) return false;
      // The blocks' interiors meet `region` only inside these boxes; so do their common
      // points. Shrinking stops at a fixed point (finitely many candidates).
      const Box common = tightened(a_, region).intersection(tightened(b_, region));
      if (interior_empty(common)) return false;
      if (common == region) return true;
      region = common;
    }
  }

 private:
  static constexpr int splits_per_axis = 2;

  /// The smallest box inside `region` whose interior holds every interior point the block has
  /// in `region`'s interior, with sides at candidate coordinates (binary searches: a block
  /// that misses the part of the region beyond a plane misses it beyond every farther one).
  Box tightened(const BlockProbe& block, const Box& region) const {
    Box tight = region;
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<double>& values = coordinates_[axis];
      const auto first = std::upper_bound(values.begin(), values.end(), region.lo[axis]);
      const auto last = std::lower_bound(values.begin(), values.end(), region.hi[axis]);
      const std::vector<double> inner(first, last);
      tight.hi[axis] = search_side(block, region, axis, inner, true);
      tight.lo[axis] = search_side(block, region, axis, inner, false);
    }
    return tight;
  }

  /// For the upper side: the least of lo, `inner` (ascending) and hi such that the block
  /// misses the region beyond it; for the lower side the greatest such value.
  static double search_side(const BlockProbe& block, const Box& region, int axis,
                            const std::vector<double>& inner, bool upper) {
    const auto misses_beyond = [&](double value) {
      Box beyond = region;
      (upper ? beyond.lo : beyond.hi)[axis] = value;
      return block.interior_misses(beyond);
    };
    // Candidates in order away from the far side: index 0 is the far side itself (always
    // missed), index n + 1 the near side (not missed: the block meets the region).
    const int n = static_cast<int>(inner.size());
    const auto candidate = [&](int k) {
      if (k == 0) return upper ? region.hi[axis] : region.lo[axis];
      if (k == n + 1) return upper ? region.lo[axis] : region.hi[axis];
      return upper ? inner[n - k] : inner[k - 1];
    };
    int missed = 0;
    int met = n + 1;
    while (met - missed > 1) {
      const int middle = missed + (met - missed) / 2;
      if (misses_beyond(candidate(middle))) {
        missed = middle;
      } else {
        met = middle;
      }
    }
    return candidate(missed);
  }

  /// Planes through `region`'s interior at the coordinates most shared by both blocks'
  /// vertices, a few per axis, most shared first.
  std::vector<std::pair<int, double>> split_candidates(const Box& region) const {
    struct Candidate {
      int shared;
      int axis;
      double value;
    };
    std::vector<Candidate> all;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Candidate> on_axis;
      const std::vector<double>& values = coordinates_[axis];
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (shared_[axis][k] > 0 && region.lo[axis] < values[k] && values[k] < region.hi[axis]) {
          on_axis.push_back({shared_[axis][k], axis, values[k]});
        }
      }
      const auto more_shared = [](const Candidate& x, const Candidate& y) {
        return x.shared != y.shared ? x.shared > y.shared : x.value < y.value;
      };
      const std::size_t keep = std::min<std::size_t>(splits_per_axis, on_axis.size());
      std::partial_sort(on_axis.begin(), on_axis.begin() + keep, on_axis.end(), more_shared);
      all.insert(all.end(), on_axis.begin(), on_axis.begin() + keep);
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const Candidate& x, const Candidate& y) { return x.shared > y.shared; });
    std::vector<std::pair<int, double>> out;
    out.reserve(all.size());
    for (const Candidate& c : all) out.emplace_back(c.axis, c.value);
    return out;
  }

  BlockProbe a_;
  BlockProbe b_;
  std::array<std::vector<double>, 3> coordinates_;  ///< distinct vertex coordinates, ascending
  std::array<std::vector<int>, 3> shared_;          ///< min of both blocks' vertex counts there
};

}  // namespace

std::vector<Box> overlap_regions(const Mesh& a, const Mesh& b, int max_splits) {
  const Box box_a = bounding_box(a);
  const Box box_b = bounding_box(b);
  if (!box_a.overlaps_interior(box_b)) return {};
  const Box common = box_a.intersection(box_b);
  const Separation separation(a, b);
  // A block cut from a box minus earlier boxes misses each earlier block's bounding box, and
  // a block's interior lies in the open interior of its own bounding box.
  if (separation.a_misses(box_b) || separation.b_misses(box_a)) return {};
  // The same up to rounding noise (a rotation round trip moves contact faces by a few ulps):
  // the common points then lie within that noise of the other's box boundary.
  const double noise = rounding_noise(box_a, box_b);
  if (separation.a_misses(shrunk(box_b, noise))) return boundary_slabs(box_b, noise, common);
  if (separation.b_misses(shrunk(box_a, noise))) return boundary_slabs(box_a, noise, common);
  std::vector<Box> leaves;
  separation.unresolved(common, max_splits, leaves);
  return leaves;
}

bool interiors_disjoint_by_planes(const Mesh& a, const Mesh& b, int max_splits) {
  return overlap_regions(a, b, max_splits).empty();
}

}  // namespace hfb
