#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <random>

#include "hfb/grow/obstacles.hpp"

namespace hfb {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

// Independent oracle: with small integer coordinates every feature is at least 1/100 apart,
// so meeting the open box is meeting the closed box shrunk by a tiny margin.
bool oracle_meets_open_box(const Corners& t, const Box& box) {
  if ((box.hi - box.lo).minCoeff() <= 0.0) return false;
  const double eps = 1e-7;
  const K::Iso_cuboid_3 shrunk(K::Point_3(box.lo.x() + eps, box.lo.y() + eps, box.lo.z() + eps),
                               K::Point_3(box.hi.x() - eps, box.hi.y() - eps, box.hi.z() - eps));
  const auto p = [](const Vec3& v) { return K::Point_3(v.x(), v.y(), v.z()); };
  const K::Point_3 a = p(t[0]), b = p(t[1]), c = p(t[2]);
  if (!CGAL::collinear(a, b, c)) return CGAL::do_intersect(K::Triangle_3(a, b, c), shrunk);
  // Degenerate triangles are segments or points, which CGAL's triangle test does not take.
  K::Segment_3 longest(a, b);
  for (const K::Segment_3& s : {K::Segment_3(b, c), K::Segment_3(a, c)}) {
    if (s.squared_length() > longest.squared_length()) longest = s;
  }
  if (longest.is_degenerate()) return !shrunk.has_on_unbounded_side(a);
  return CGAL::do_intersect(longest, shrunk);
}

Corners random_triangle(std::mt19937_64& rng, bool allow_point) {
  std::uniform_int_distribution<int> coordinate(0, 4);
  Corners c;
  for (Vec3& v : c) v = Vec3(coordinate(rng), coordinate(rng), coordinate(rng));
  if (allow_point && rng() % 8 == 0) c[1] = c[2] = c[0];
  return c;
}

Box random_box(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> coordinate(0, 4);
  Box box;
  for (int k = 0; k < 3; ++k) {
    int a = coordinate(rng), b = coordinate(rng);
    if (a > b) std::swap(a, b);
    box.lo[k] = a;
    box.hi[k] = b;
  }
  return box;
}

TEST(Obstacles, TouchingTheBoundaryIsAllowed) {
  const Box box{Vec3(0, 0, 0), Vec3(2, 2, 2)};
  // In the base plane, on a side face, touching along an edge, touching at a corner.
  EXPECT_FALSE(triangle_meets_open_box({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)}, box));
  EXPECT_FALSE(triangle_meets_open_box({Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(2, 0, 2)}, box));
  EXPECT_FALSE(triangle_meets_open_box({Vec3(0, 0, 2), Vec3(2, 0, 2), Vec3(1, -1, 3)}, box));
  EXPECT_FALSE(triangle_meets_open_box({Vec3(2, 2, 2), Vec3(3, 3, 2), Vec3(3, 2, 3)}, box));
  // Crossing the interior: through a face, an edge through the interior, a big triangle
  // slicing the whole box with no vertex inside.
  EXPECT_TRUE(triangle_meets_open_box({Vec3(1, 1, 1), Vec3(5, 1, 1), Vec3(5, 5, 1)}, box));
  EXPECT_TRUE(triangle_meets_open_box({Vec3(-1, 1, 1), Vec3(3, 1, 1), Vec3(3, 1, 5)}, box));
  EXPECT_TRUE(triangle_meets_open_box({Vec3(-10, -10, 1), Vec3(10, -10, 1), Vec3(0, 10, 1)}, box));
  // A flat box has no interior.
  EXPECT_FALSE(triangle_meets_open_box({Vec3(-10, -10, 1), Vec3(10, -10, 1), Vec3(0, 10, 1)},
                                       Box{Vec3(0, 0, 1), Vec3(2, 2, 1)}));
}

TEST(Obstacles, OpenBoxTestAgreesWithAnIndependentOracle) {
  std::mt19937_64 rng(7);
  int meets = 0;
  for (int i = 0; i < 20000; ++i) {
    const Corners t = random_triangle(rng, true);
    const Box box = random_box(rng);
    const bool expected = oracle_meets_open_box(t, box);
    ASSERT_EQ(triangle_meets_open_box(t, box), expected) << "case " << i;
    meets += expected;
  }
  EXPECT_GT(meets, 2000);  // the sample exercises both answers
}

TEST(Obstacles, AdvanceLimitIsTheExactMaximalExtension) {
  std::mt19937_64 rng(11);
  int limited = 0;
  for (int i = 0; i < 20000; ++i) {
    const Corners t = random_triangle(rng, true);
    Box box = random_box(rng);
    if (oracle_meets_open_box(t, box)) continue;  // start from a valid box
    const int axis = static_cast<int>(rng() % 3);
    const int side = rng() % 2 ? 1 : -1;
    const double bound = side > 0 ? 6.0 : -2.0;
    const auto limit = advance_limit(t, box, axis, side, bound);
    Box grown = box;
    (side > 0 ? grown.hi : grown.lo)[axis] = limit ? *limit : bound;
    ASSERT_FALSE(oracle_meets_open_box(t, grown)) << "case " << i << ": limit lets the box in " << t[0].transpose() << " | " << t[1].transpose() << " | " << t[2].transpose() << " box " << box.lo.transpose() << " / " << box.hi.transpose() << " axis " << axis << " side " << side << " limit " << (limit ? *limit : -99);
    if (limit) {
      ++limited;
      (side > 0 ? grown.hi : grown.lo)[axis] += side * 1e-5;
      ASSERT_TRUE(oracle_meets_open_box(t, grown)) << "case " << i << ": limit is not maximal";
    }
  }
  EXPECT_GT(limited, 1000);
}

TEST(Obstacles, AdvanceLimitWithRealCoordinatesIsTight) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(0.0, 4.0);
  int limited = 0;
  for (int i = 0; i < 10000; ++i) {
    Corners t;
    for (Vec3& v : t) v = Vec3(coordinate(rng), coordinate(rng), coordinate(rng));
    Box box;
    box.extend(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
    box.extend(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
    if (triangle_meets_open_box(t, box)) continue;
    const int axis = static_cast<int>(rng() % 3);
    const int side = rng() % 2 ? 1 : -1;
    const auto limit = advance_limit(t, box, axis, side, side > 0 ? 6.0 : -2.0);
    if (!limit) continue;
    ++limited;
    Box grown = box;
    (side > 0 ? grown.hi : grown.lo)[axis] = *limit;
    ASSERT_FALSE(triangle_meets_open_box(t, grown)) << "case " << i;
    // A few units in the last place further and the triangle is inside.
    (side > 0 ? grown.hi : grown.lo)[axis] += side * 1e-12;
    ASSERT_TRUE(triangle_meets_open_box(t, grown)) << "case " << i;
  }
  EXPECT_GT(limited, 800);
}

TEST(Obstacles, SetQueriesMatchBruteForce) {
  std::mt19937_64 rng(3);
  std::vector<Corners> triangles;
  for (int i = 0; i < 60; ++i) triangles.push_back(random_triangle(rng, true));
  const ObstacleSet set(triangles);
  for (int i = 0; i < 2000; ++i) {
    Box box = random_box(rng);
    bool any = false;
    for (const Corners& t : triangles) any = any || triangle_meets_open_box(t, box);
    ASSERT_EQ(set.meets_open_box(box), any);
    if (any) continue;
    const int axis = static_cast<int>(rng() % 3);
    const int side = rng() % 2 ? 1 : -1;
    const double bound = side > 0 ? 6.0 : -2.0;
    double expected = bound;
    for (const Corners& t : triangles) {
      if (auto limit = advance_limit(t, box, axis, side, bound)) {
        expected = side > 0 ? std::min(expected, *limit) : std::max(expected, *limit);
      }
    }
    ASSERT_EQ(set.advance_limit(box, axis, side, bound), expected) << "case " << i;
  }
}

}  // namespace
}  // namespace hfb
