// The overlap check's plane filter (overlap_regions) must agree with exact corefinement: a
// pair it proves disjoint has an exact intersection volume of 0, and whatever it leaves
// unproven is bounded by the boxes it returns.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "hfb/validate/checks.hpp"

#include "support/box_union.hpp"

namespace hfb {
namespace {

using test::box;
using test::union_of_boxes;

double volume_of(const std::vector<Box>& boxes) {
  double total = 0.0;
  for (const Box& b : boxes) total += b.volume();
  return total;
}

/// The filter's verdict agrees with corefinement; returns whether it proved the pair.
bool filter_agrees(const Mesh& a, const Mesh& b) {
  const std::vector<Box> regions = overlap_regions(a, b);
  const OverlapVolume exact = corefined_intersection_volume(a, b);
  EXPECT_TRUE(exact.computed);
  if (regions.empty()) {
    EXPECT_EQ(exact.volume, 0.0);
  } else {
    EXPECT_GE(volume_of(regions) * (1.0 + 1e-12), exact.volume);
  }
  EXPECT_EQ(interiors_disjoint_by_planes(a, b), regions.empty());
  return regions.empty();
}

/// The prism over the triangle (p, q, r) (counter-clockwise in xy) from z = 0 to z = 1.
Mesh prism(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
  Mesh mesh;
  for (double z : {0.0, 1.0}) {
    for (const Eigen::Vector2d& c : {p, q, r}) mesh.vertices.emplace_back(c.x(), c.y(), z);
  }
  mesh.faces = {{0, 2, 1}, {3, 4, 5}};
  for (int e = 0; e < 3; ++e) {
    const int n = (e + 1) % 3;
    mesh.faces.push_back({e, n, n + 3});
    mesh.faces.push_back({e, n + 3, e + 3});
  }
  return mesh;
}

TEST(OverlapFilter, ProvesTouchingBlocksDisjoint) {
  const Mesh cube = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  // Along a face, part of a face, an edge, a vertex; and with overlapping bounding boxes.
  for (const Box& other : {box(1, 0, 0, 2, 1, 1), box(1, 0.5, 0.5, 2, 2, 2), box(1, 1, 0, 2, 2, 1),
                           box(1, 1, 1, 2, 2, 2), box(0, 0, 1, 1, 1, 3)}) {
    EXPECT_TRUE(filter_agrees(cube, union_of_boxes({other})));
  }
  // A cube in the notch of an L, and an L wrapped around another L's corner.
  const Mesh l_shape = union_of_boxes({box(0, 0, 0, 2, 1, 1), box(0, 1, 0, 1, 2, 1)});
  EXPECT_TRUE(filter_agrees(l_shape, union_of_boxes({box(1, 1, 0, 2, 2, 1)})));
  EXPECT_TRUE(
      filter_agrees(l_shape, union_of_boxes({box(1, 1, 0, 3, 3, 1), box(2, 0, 0, 3, 1, 1)})));
  // Interlocking steps: each block reaches into the other's bounding box.
  EXPECT_TRUE(filter_agrees(
      union_of_boxes({box(0, 0, 0, 3, 1, 1), box(0, 0, 1, 2, 1, 2), box(0, 0, 2, 1, 1, 3)}),
      union_of_boxes({box(1, 0, 2, 3, 1, 3), box(2, 0, 1, 3, 1, 2)})));
}

TEST(OverlapFilter, ABlockWrappedAroundAnotherIsProvenOrBoundedByRoundingNoise) {
  // A U-shaped block around a cube (left, right and over it): no single plane separates
  // them, but the U misses the cube's box.
  const Mesh cube = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  const Mesh wrap =
      union_of_boxes({box(-1, 0, 0, 0, 1, 1), box(1, 0, 0, 2, 1, 1), box(-1, 0, 1, 2, 1, 2)});
  EXPECT_TRUE(filter_agrees(cube, wrap));
  EXPECT_TRUE(filter_agrees(wrap, cube));
  // Its inner faces a few ulps into the cube, as a rotation round trip leaves them: the
  // overlap is bounded by slabs of rounding-noise thickness along the U's box.
  const double in = std::nextafter(1.0, 0.0);
  const Mesh noisy =
      union_of_boxes({box(-1, 0, 0, 1e-15, 1, 1), box(in, 0, 0, 2, 1, 1), box(-1, 0, in, 2, 1, 2)});
  EXPECT_FALSE(filter_agrees(cube, noisy));
  const double bound = volume_of(overlap_regions(cube, noisy));
  EXPECT_GT(bound, 0.0);
  EXPECT_LT(bound, 1e-12);
}

TEST(OverlapFilter, LeavesTinyOverlapsUnproven) {
  const Mesh cube = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  const double start = 1 - 1e-9;
  const double depth = 1 - start;  // exact
  const Mesh overlapping = union_of_boxes({box(start, 0, 0, 2, 1, 1)});
  EXPECT_FALSE(filter_agrees(cube, overlapping));
  // The leftover box is the overlap itself here: a tight bound.
  EXPECT_NEAR(volume_of(overlap_regions(cube, overlapping)), depth, 1e-24);
  EXPECT_NEAR(corefined_intersection_volume(cube, overlapping).volume, depth, 1e-24);
  // One ulp of overlap.
  EXPECT_FALSE(filter_agrees(cube, union_of_boxes({box(std::nextafter(1.0, 0.0), 0, 0, 2, 1, 1)})));
}

TEST(OverlapFilter, LeavesInterpenetratingLShapesUnproven) {
  const Mesh a = union_of_boxes({box(0, 0, 0, 2, 1, 1), box(0, 1, 0, 1, 2, 1)});
  const Mesh b = union_of_boxes({box(0.5, 0.5, 0, 3, 1.5, 1), box(2, 1.5, 0, 3, 3, 1)});
  EXPECT_FALSE(filter_agrees(a, b));
  EXPECT_NEAR(corefined_intersection_volume(a, b).volume, 1.5 * 0.5 + 0.5 * 0.5, 1e-12);
  EXPECT_NEAR(intersection_volume(a, b).volume, 1.0, 1e-12);
}

TEST(OverlapFilter, CannotProveSeparationByARotatedPlane) {
  // Two prisms splitting the unit square along its diagonal: disjoint interiors, but no
  // axis-aligned plane shows it. Unproven, and corefinement measures 0.
  const Mesh lower = prism({0, 0}, {1, 0}, {0, 1});
  const Mesh upper = prism({1, 0}, {1, 1}, {0, 1});
  EXPECT_FALSE(filter_agrees(lower, upper));
  EXPECT_EQ(intersection_volume(lower, upper).volume, 0.0);
  // Touching boxes turned off the axes: rounding moves the contact faces apart or into each
  // other by an ulp; whatever corefinement measures, the filter leaves it unproven.
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_FALSE(filter_agrees(test::transformed(union_of_boxes({box(0, 0, 0, 1, 1, 1)}), rotation),
                             test::transformed(union_of_boxes({box(1, 0, 0, 2, 1, 1)}), rotation)));
}

TEST(OverlapFilter, TheLargestBoundsAreMeasuredFirst) {
  // Two pairs of prisms split along a diagonal, which no axis-aligned box proves apart: a
  // large pair overlapping by a thin band (exact volume shift (1 - shift)), and a small pair
  // far from it that only touches. Only the large pair's bound is worth measuring.
  const double shift = 1e-3;
  const std::vector<Mesh> blocks = {
      prism({0, 0}, {1, 0}, {0, 1}), prism({1 - shift, 0}, {1 - shift, 1}, {-shift, 1}),
      prism({5, 5}, {5.05, 5}, {5, 5.05}), prism({5.05, 5}, {5.05, 5.05}, {5, 5.05})};
  const double large_overlap = shift * (1 - shift);
  const OverlapReport all = check_overlaps(blocks, 0.0, 0.0);
  ASSERT_EQ(all.pairs.size(), 1u);  // the small pair measured too: exactly 0
  EXPECT_FALSE(all.pairs[0].overlap.upper_bound);
  EXPECT_NEAR(all.total_volume, large_overlap, 1e-15);
  const OverlapReport some = check_overlaps(blocks, 0.0, 2 * large_overlap);
  ASSERT_EQ(some.pairs.size(), 2u);
  EXPECT_EQ(some.pairs[0].first, 0);
  EXPECT_FALSE(some.pairs[0].overlap.upper_bound);  // measured
  EXPECT_NEAR(some.pairs[0].overlap.volume, large_overlap, 1e-15);
  EXPECT_EQ(some.pairs[1].first, 2);
  EXPECT_TRUE(some.pairs[1].overlap.upper_bound);  // its bound is within half the tolerance
  EXPECT_GT(some.pairs[1].overlap.volume, 0.0);
  EXPECT_LE(some.pairs[1].overlap.volume, large_overlap);
}

TEST(OverlapFilter, BoundsWithinTheToleranceReplaceCorefinement) {
  // A cube, a slab overlapping its top by `depth`, and an L around both that touches them.
  const double start = 1 - 1e-9;
  const double depth = 1 - start;  // exact
  const std::vector<Mesh> blocks = {union_of_boxes({box(0, 0, 0, 1, 1, 1)}),
                                    union_of_boxes({box(0, 0, start, 1, 1, 2)}),
                                    union_of_boxes({box(1, 0, 0, 2, 1, 2), box(0, 0, 2, 2, 1, 3)})};
  const OverlapReport bounded = check_overlaps(blocks, 0.0, 1e-6);
  EXPECT_EQ(bounded.pairs_tested, 3);
  EXPECT_EQ(bounded.pairs_bounded, 1);
  ASSERT_EQ(bounded.pairs.size(), 1u);
  EXPECT_EQ(bounded.pairs[0].first, 0);
  EXPECT_EQ(bounded.pairs[0].second, 1);
  EXPECT_TRUE(bounded.pairs[0].overlap.upper_bound);
  EXPECT_GE(bounded.total_volume, depth);
  EXPECT_NEAR(bounded.total_volume, depth, 1e-17);
  // Over the tolerance, the same pair is measured exactly.
  const OverlapReport exact = check_overlaps(blocks, 0.0, 1e-10);
  EXPECT_EQ(exact.pairs_bounded, 0);
  ASSERT_EQ(exact.pairs.size(), 1u);
  EXPECT_FALSE(exact.pairs[0].overlap.upper_bound);
  EXPECT_NEAR(exact.total_volume, depth, 1e-24);
}

}  // namespace
}  // namespace hfb
