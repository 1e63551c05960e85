#include <random>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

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
    ASSERT_FALSE(oracle_meets_open_box(t, grown))
        << "case " << i << ": limit lets the box in " << t[0].transpose() << " | "
        << t[1].transpose() << " | " << t[2].transpose() << " box " << box.lo.transpose() << " / "
        << box.hi.transpose() << " axis " << axis << " side " << side << " limit "
        << (limit ? *limit : -99);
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
  triangles.reserve(60);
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

#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include <tbb/global_control.h>

#include "hfb/grow/coverage.hpp"
#include "hfb/grow/grow.hpp"
#include "hfb/grow/patches.hpp"
#include "hfb/grow/refine.hpp"
#include "hfb/mesh/facing.hpp"
#include "hfb/mesh/load.hpp"

#include "support/box_union.hpp"
#include "support/meshes.hpp"

namespace hfb {
namespace {

using test::box_mesh;

// Every edge is used exactly twice, once in each orientation.
bool is_closed_and_oriented(const Mesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (const Triangle& t : m.faces) {
    for (int i = 0; i < 3; ++i) ++count[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [edge, n] : count) {
    if (n != 1 || count.find({edge.second, edge.first}) == count.end()) return false;
  }
  return true;
}

TEST(Refine, SplitsSelectedFacesAndStaysClosed) {
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  ASSERT_TRUE(is_closed_and_oriented(cube));
  const RefineResult refined = refine_faces(cube, {0});
  EXPECT_TRUE(is_closed_and_oriented(refined.mesh));
  EXPECT_EQ(refined.split_faces, 1);
  EXPECT_GE(refined.bisected_faces, 2);  // the neighbours across its edges
  EXPECT_NEAR(surface_area(refined.mesh), 6.0, 1e-12);
  EXPECT_NEAR(signed_volume(refined.mesh), 1.0, 1e-12);
  for (int f = 0; f < static_cast<int>(refined.mesh.faces.size()); ++f) {
    EXPECT_GT(face_area(refined.mesh, f), 0.0);
  }
}

TEST(Coverage, FacesInABoxPlaneCountOnlyWhenTheirMaterialIsInside) {
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Box whole{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  for (int f = 0; f < 12; ++f) EXPECT_TRUE(covers(cube, f, whole)) << f;
  // The box above the cube touches its top face from outside: the material is not in it.
  const Box above{Vec3(0, 0, 1), Vec3(1, 1, 2)};
  for (int f = 0; f < 12; ++f) EXPECT_FALSE(covers(cube, f, above)) << f;
  EXPECT_EQ(CoverageIndex(cube).covered_faces(whole).size(), 12u);
}

// Whole subtrees of the index are taken without testing their faces: the result must still be
// exactly the faces `covers` accepts, also for boxes whose planes hold faces.
TEST(Coverage, TheIndexFindsExactlyTheCoveredFaces) {
  Mesh mesh = test::union_of_boxes(
      {test::box(0, 0, 0, 3, 1, 1), test::box(0, 0, 1, 1, 1, 2), test::box(2, 0, 1, 3, 1, 2)});
  for (int round = 0; round < 3; ++round) {
    std::vector<int> all(mesh.faces.size());
    std::iota(all.begin(), all.end(), 0);
    mesh = refine_faces(mesh, all).mesh;
  }
  const CoverageIndex coverage(mesh);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> half_steps(-1, 7);  // -0.5 .. 3.5 in steps of 0.5
  int nonempty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Box box;
    for (int axis = 0; axis < 3; ++axis) {
      const int a = half_steps(rng), b = half_steps(rng);
      box.lo[axis] = 0.5 * std::min(a, b);
      box.hi[axis] = 0.5 * std::max(a, b);
    }
    std::vector<int> expected;
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      if (covers(mesh, f, box)) expected.push_back(f);
    }
    nonempty += expected.empty() ? 0 : 1;
    ASSERT_EQ(coverage.covered_faces(box), expected) << trial;
  }
  EXPECT_GT(nonempty, 50);
}

// The patches of a box milled along +z over a mesh made of boxes.
std::vector<Patch> patches_of(const Mesh& mesh, const Box& box) {
  const CoverageIndex coverage(mesh);
  return split_into_patches(mesh, face_neighbours(mesh), coverage, box, Direction::pos_z,
                            coverage.covered_faces(box));
}

// A U: two towers on a slab.
Mesh two_towers() {
  return test::union_of_boxes(
      {test::box(0, 0, 0, 3, 1, 1), test::box(0, 0, 1, 1, 1, 2), test::box(2, 0, 1, 3, 1, 2)});
}

TEST(Patches, TheTopsOfTwoTowersAreTwoNarrowedBoxes) {
  // The valley floor that joins the towers lies below the box.
  const Mesh u = two_towers();
  const Box above_floor = test::box(-0.5, -0.5, 1.5, 3.5, 1.5, 2.5);
  const std::vector<Patch> patches = patches_of(u, above_floor);
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[0].box.lo, Vec3(0, 0, 1.5));
  EXPECT_EQ(patches[0].box.hi, Vec3(1, 1, 2.5));
  EXPECT_EQ(patches[1].box.lo, Vec3(2, 0, 1.5));
  EXPECT_EQ(patches[1].box.hi, Vec3(3, 1, 2.5));
  EXPECT_EQ(patches[0].covered.size() + patches[1].covered.size(),
            CoverageIndex(u).covered_faces(above_floor).size());
}

TEST(Patches, ABoxReachingTheValleyFloorStaysWhole) {
  const Mesh u = two_towers();
  const Box with_floor = test::box(-0.5, -0.5, 0.5, 3.5, 1.5, 2.5);
  const std::vector<Patch> patches = patches_of(u, with_floor);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_EQ(patches[0].box.lo, with_floor.lo);
  EXPECT_EQ(patches[0].box.hi, with_floor.hi);
  EXPECT_EQ(patches[0].covered, CoverageIndex(u).covered_faces(with_floor));
}

TEST(Patches, CoveredFacesJoinedOnlyByFacesPartlyInsideAreOnePatch) {
  // A wall across a slab parts its top in two; the wall's sides, reaching out of the box's
  // top, are not covered but lie in the box and join the two parts.
  const Mesh walled =
      test::union_of_boxes({test::box(0, 0, 0, 3, 1, 1), test::box(1.4, 0, 1, 1.6, 1, 3)});
  const Box low = test::box(-0.5, -0.5, 0.5, 3.5, 1.5, 2);
  const std::vector<int> covered = CoverageIndex(walled).covered_faces(low);
  const auto neighbours = face_neighbours(walled);
  // The covered faces themselves are not edge-connected (the wall's sides are not covered).
  const bool wall_side_covered = std::any_of(covered.begin(), covered.end(), [&](int f) {
    return face_normal(walled, f).x() != 0.0 && face_box(walled, f).lo.z() >= 1.0 &&
           face_box(walled, f).lo.x() >= 1.4 && face_box(walled, f).hi.x() <= 1.6;
  });
  ASSERT_FALSE(wall_side_covered);
  const std::vector<Patch> patches = patches_of(walled, low);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_EQ(patches[0].box.lo, low.lo);
  EXPECT_EQ(patches[0].box.hi, low.hi);
  EXPECT_EQ(patches[0].covered, covered);
}

TEST(ExactGrowth, ACubeIsOneBlockFromItsTop) {
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1));
  std::vector<Corners> obstacles;
  for (int f = 0; f < 12; ++f) {
    if (faces_against(cube, f, Direction::pos_z)) {
      const Triangle& t = cube.faces[f];
      obstacles.push_back({cube.vertices[t[0]], cube.vertices[t[1]], cube.vertices[t[2]]});
    }
  }
  const ObstacleSet set(obstacles);
  const Box seed{Vec3(0.5, 0.25, 0.9), Vec3(0.6, 0.5, 1.0)};
  for (GrowthOrder order : {GrowthOrder::even, GrowthOrder::lateral_first}) {
    const Box grown = grow_exact(seed, Direction::pos_z, set, SizeLimits{bounding_box(cube), {}},
                                 {order, 0.05, 0.25});
    EXPECT_EQ(grown, bounding_box(cube));
  }
  // A chamber 0.5 high along the milling axis and 1 x 2 across keeps the box inside it.
  const SizeLimits chamber{bounding_box(cube), Vec3(1.0, 2.0, 0.5)};
  const Box limited =
      grow_exact(seed, Direction::pos_z, set, chamber, {GrowthOrder::even, 0.05, 0.25});
  EXPECT_TRUE(chamber.admits(limited, Direction::pos_z));
  EXPECT_DOUBLE_EQ(limited.extent().z(), 0.5);
  EXPECT_DOUBLE_EQ(limited.extent().x(), 2.0);
}

// A prism along y from y = 0 to 1 over a profile in x-z, its two caps triangulated by `cap`
// (triangles of profile indices), turned outward if need be.
Mesh prism_along_y(const std::vector<std::pair<double, double>>& profile,
                   const std::vector<Triangle>& cap) {
  Mesh m;
  const int n = static_cast<int>(profile.size());
  for (double y : {0.0, 1.0}) {
    for (const auto& [x, z] : profile) m.vertices.emplace_back(x, y, z);
  }
  for (int i = 0; i < n; ++i) {  // side walls
    const int j = (i + 1) % n;
    m.faces.push_back({i, j, n + j});
    m.faces.push_back({i, n + j, n + i});
  }
  for (const Triangle& t : cap) {
    m.faces.push_back({t[0], t[2], t[1]});
    m.faces.push_back({n + t[0], n + t[1], n + t[2]});
  }
  if (signed_volume(m) < 0.0) {
    for (Triangle& t : m.faces) std::swap(t[1], t[2]);
  }
  return m;
}

// An upside-down T: a wide slab with a narrower slab on top. Every box must be valid and
// every face covered; the result must not depend on the number of threads.
Mesh stepped_solid() {
  // The caps: the profile split into three rectangles, fanned by hand to stay conforming.
  return prism_along_y({{0, 0}, {3, 0}, {3, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}},
                       {{0, 1, 2}, {0, 2, 3}, {0, 3, 6}, {0, 6, 7}, {6, 3, 4}, {6, 4, 5}});
}

TEST(GrowCandidates, EveryFaceCoveredByValidBoxesWhateverTheThreads) {
  const Mesh solid = stepped_solid();
  ASSERT_TRUE(is_closed_and_oriented(solid));
  ASSERT_GT(signed_volume(solid), 0.0);
  GrowOptions options;
  options.exact.min_step = 0.1;
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return grow_candidates(solid, options);
  };
  const Candidates one = run(1);
  const Candidates two = run(2);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    EXPECT_EQ(one.boxes[i].box, two.boxes[i].box);
    EXPECT_EQ(one.boxes[i].direction, two.boxes[i].direction);
  }
  std::vector<char> covered(one.mesh.faces.size(), 0);
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    const CandidateBox& c = one.boxes[i];
    for (int f = 0; f < static_cast<int>(one.mesh.faces.size()); ++f) {
      const Triangle& t = one.mesh.faces[f];
      if (faces_against(one.mesh, f, c.direction)) {
        EXPECT_FALSE(triangle_meets_open_box(
            {one.mesh.vertices[t[0]], one.mesh.vertices[t[1]], one.mesh.vertices[t[2]]}, c.box));
      }
    }
    for (int f : one.covered_faces[i]) covered[f] = 1;
  }
  EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](char c) { return c != 0; }));
  // The +z box from the top of the step reaches the bottom only within the step's footprint,
  // so the solid needs more than one +z box; it needs none milled along y (the caps are
  // covered by the boxes whose side planes they lie in).
  EXPECT_GE(one.boxes.size(), 2u);
}

}  // namespace
}  // namespace hfb

#include "hfb/core/error.hpp"
#include "hfb/field/field_set.hpp"
#include "hfb/grow/paper_growth.hpp"

#include "support/support.hpp"

namespace hfb {
namespace {

FieldSet fine_fields(const Mesh& mesh, double spacing_scale,
                     std::optional<MaxHeight> max_height = std::nullopt) {
  FieldOptions options;
  options.grid.spacing_scale = spacing_scale;
  options.max_height = max_height;
  return build_fields(mesh, options);
}

std::vector<Corners> obstacle_triangles(const Mesh& mesh, Direction d) {
  std::vector<Corners> obstacles;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (faces_against(mesh, f, d)) {
      const Triangle& t = mesh.faces[f];
      obstacles.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
    }
  }
  return obstacles;
}

TEST(PaperGrowth, GrowsOverACubeFromItsTopWithinTheChamber) {
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1));
  const FieldSet fields = fine_fields(cube, 0.1);
  const ObstacleSet set(obstacle_triangles(cube, Direction::pos_z));
  const Box seed{Vec3(0.5, 0.25, 0.9), Vec3(0.6, 0.5, 1.0)};
  int iterations = 0;
  const Box grown = minimise_box_energy(seed, Direction::pos_z, fields,
                                        SizeLimits{bounding_box(cube), {}}, {}, &iterations);
  EXPECT_GT(iterations, 1);
  // The whole top, and down the walls until about two cells above the forbidden bottom.
  for (int f : {2, 3}) EXPECT_TRUE(covers(cube, f, grown)) << f;
  EXPECT_LT(grown.lo.z(), 3.0 * fields.grid.spacing());
  EXPECT_FALSE(set.meets_open_box(grown));
  // A chamber 0.5 high along the milling axis and 1 x 2 across: the barriers hold the box
  // inside it (the seed is longer along y, so y gets the tray's 2).
  const SizeLimits chamber{bounding_box(cube), Vec3(1.0, 2.0, 0.5)};
  const PaperGrowthResult limited =
      grow_paper(seed, Direction::pos_z, fields, set, chamber, {}, {GrowthOrder::even, 0.05, 0.25});
  EXPECT_FALSE(limited.shrunk);
  EXPECT_TRUE(chamber.admits(limited.box, Direction::pos_z));
  EXPECT_TRUE(limited.box.contains(seed));
  EXPECT_GT(limited.box.extent().x(), 0.9);
  EXPECT_LE(limited.box.extent().x(), 1.0);
  EXPECT_EQ(limited.box.extent().y(), 1.0);
  PaperGrowthOptions bad;
  bad.barrier_width = 0.0;
  EXPECT_THROW(minimise_box_energy(seed, Direction::pos_z, fields, chamber, bad), UsageError);
}

TEST(PaperGrowth, ABoxTheFieldMissesAnObstacleInIsShrunkUntilValid) {
  // The field knows the cube only; the exact test also knows a small downward-facing triangle
  // inside it, which the minimiser's box runs into.
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1));
  const FieldSet fields = fine_fields(cube, 0.1);
  std::vector<Corners> obstacles = obstacle_triangles(cube, Direction::pos_z);
  obstacles.push_back({Vec3(1.2, 0.4, 0.5), Vec3(1.3, 0.5, 0.5), Vec3(1.2, 0.5, 0.5)});
  const ObstacleSet set(obstacles);
  const Box seed{Vec3(0.5, 0.25, 0.9), Vec3(0.6, 0.5, 1.0)};
  const SizeLimits limits{bounding_box(cube), {}};
  const ExactGrowthOptions shrink{GrowthOrder::even, 0.05, 0.25};
  const PaperGrowthResult result =
      grow_paper(seed, Direction::pos_z, fields, set, limits, {}, shrink);
  EXPECT_TRUE(result.shrunk);
  EXPECT_FALSE(set.meets_open_box(result.box));
  EXPECT_TRUE(result.box.contains(seed));
  const Box proposed = minimise_box_energy(seed, Direction::pos_z, fields, limits, {});
  EXPECT_TRUE(set.meets_open_box(proposed));
  EXPECT_TRUE(proposed.contains(result.box));
}

TEST(PaperGrowth, EveryFaceCoveredByValidBoxesWithinTheLimitsWhateverTheThreads) {
  const Mesh solid = stepped_solid();
  // A height limit that leaves deep nodes in the slab and the step, and a chamber.
  const FieldSet fields = fine_fields(solid, 0.08, MaxHeight{0.26, MaxHeight::Unit::model_units});
  ASSERT_GT(fields.stats.deep_nodes, 0);
  GrowOptions options;
  options.method = GrowthMethod::paper;
  options.exact.min_step = fields.grid.spacing();
  options.chamber = Vec3(3.0, 3.0, 1.5);  // every seed fits; binds along the axis
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return grow_candidates(solid, options, fields.deep_points, &fields);
  };
  const Candidates one = run(1);
  const Candidates two = run(2);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    EXPECT_EQ(one.boxes[i].box, two.boxes[i].box);
    EXPECT_EQ(one.boxes[i].direction, two.boxes[i].direction);
    EXPECT_EQ(one.boxes[i].shrunk, two.boxes[i].shrunk);
  }
  EXPECT_EQ(one.stats.shrunk_boxes, two.stats.shrunk_boxes);
  // Every deep node, not only those passed as obstacle points, stays out of every box.
  const DeepNodes depth = find_deep_nodes(solid, fields.grid, 0.26);
  std::vector<Vec3> deep;
  for (int k = 0; k < fields.grid.nodes(); ++k) {
    for (int j = 0; j < fields.grid.nodes(); ++j) {
      for (int i = 0; i < fields.grid.nodes(); ++i) {
        if (depth.deep[fields.grid.node_index(i, j, k)])
          deep.push_back(fields.grid.node_position(i, j, k));
      }
    }
  }
  ASSERT_GT(deep.size(), fields.deep_points.size());
  const SizeLimits limits{bounding_box(solid), options.chamber};
  std::vector<char> covered(one.mesh.faces.size(), 0);
  for (std::size_t b = 0; b < one.boxes.size(); ++b) {
    const CandidateBox& c = one.boxes[b];
    EXPECT_TRUE(limits.admits(c.box, c.direction));
    for (const Corners& t : obstacle_triangles(one.mesh, c.direction)) {
      EXPECT_FALSE(triangle_meets_open_box(t, c.box));
    }
    for (const Vec3& p : deep) EXPECT_FALSE(triangle_meets_open_box({p, p, p}, c.box));
    for (int f : one.covered_faces[b]) covered[f] = 1;
  }
  EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](char c) { return c != 0; }));
  EXPECT_LE(one.stats.shrunk_boxes, one.stats.seeds);
}

// The paper method on shared models (the smallest, and one with a height limit): every box
// valid by the exact test, no deep node inside any box, every face covered, same boxes on 1
// and 2 threads.
TEST(PaperGrowth, SharedModelsGetValidCoveringBoxesWhateverTheThreads) {
  const std::optional<std::filesystem::path> dir = test::shared_models_dir();
  if (!dir) GTEST_SKIP() << "shared models folder not found";
  for (const auto& [file, height] : {std::pair<const char*, double>{"airplane.obj", 0.0},
                                     std::pair<const char*, double>{"egea-smooth.obj", 0.1}}) {
    const Mesh mesh = load_solid(*dir / file).mesh;
    ASSERT_GT(mesh.faces.size(), 1000u) << file;
    FieldOptions field_options;
    if (height > 0.0) field_options.max_height = MaxHeight{height};
    const FieldSet fields = build_fields(mesh, field_options);
    GrowOptions options;
    options.method = GrowthMethod::paper;
    options.exact.min_step = fields.grid.spacing();
    const auto run = [&](int threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      return grow_candidates(mesh, options, fields.deep_points, &fields);
    };
    const Candidates one = run(1);
    const Candidates two = run(2);
    ASSERT_EQ(one.boxes.size(), two.boxes.size()) << file;
    for (std::size_t i = 0; i < one.boxes.size(); ++i) {
      ASSERT_EQ(one.boxes[i].box, two.boxes[i].box) << file;
      ASSERT_EQ(one.boxes[i].direction, two.boxes[i].direction) << file;
    }
    std::vector<char> deep;
    if (height > 0.0) {
      deep = find_deep_nodes(mesh, fields.grid, fields.stats.max_height).deep;
      ASSERT_GT(fields.stats.deep_nodes, 0) << file;
    }
    const Mesh& refined = one.mesh;
    std::vector<char> covered(refined.faces.size(), 0);
    for (std::size_t b = 0; b < one.boxes.size(); ++b) {
      const CandidateBox& c = one.boxes[b];
      for (int f = 0; f < static_cast<int>(refined.faces.size()); ++f) {
        if (!face_box(refined, f).overlaps_interior(c.box) ||
            !faces_against(refined, f, c.direction)) {
          continue;
        }
        const Triangle& t = refined.faces[f];
        ASSERT_FALSE(triangle_meets_open_box(
            {refined.vertices[t[0]], refined.vertices[t[1]], refined.vertices[t[2]]}, c.box))
            << file << ": box " << b << " holds obstacle face " << f;
      }
      if (!deep.empty()) {
        const Vec3 lo = fields.grid.to_grid(c.box.lo), hi = fields.grid.to_grid(c.box.hi);
        for (int k = static_cast<int>(std::ceil(lo.z())); k <= hi.z(); ++k) {
          for (int j = static_cast<int>(std::ceil(lo.y())); j <= hi.y(); ++j) {
            for (int i = static_cast<int>(std::ceil(lo.x())); i <= hi.x(); ++i) {
              if (!deep[fields.grid.node_index(i, j, k)]) continue;
              const Vec3 p = fields.grid.node_position(i, j, k);
              ASSERT_FALSE(triangle_meets_open_box({p, p, p}, c.box))
                  << file << ": box " << b << " holds a deep node";
            }
          }
        }
      }
      for (int f : one.covered_faces[b]) covered[f] = 1;
    }
    EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](char c) { return c != 0; })) << file;
  }
}

}  // namespace
}  // namespace hfb

#include "hfb/mesh/load.hpp"
#include "hfb/shapes/registry.hpp"

namespace hfb {
namespace {

// The invariants every candidate set must satisfy, checked by brute force: each box strictly
// valid (no face facing against its direction, and no deep point, in its open interior), inside
// the chamber, and every face covered by some box.
void expect_valid_covering_boxes(const Candidates& c, const std::vector<Vec3>& deep_points,
                                 const std::optional<Vec3>& chamber, const std::string& name) {
  const Mesh& mesh = c.mesh;
  const SizeLimits limits{bounding_box(mesh), chamber};
  std::vector<char> covered(mesh.faces.size(), 0);
  for (std::size_t b = 0; b < c.boxes.size(); ++b) {
    const CandidateBox& box = c.boxes[b];
    ASSERT_TRUE(limits.admits(box.box, box.direction))
        << name << ": box " << b << " extent " << box.box.extent().transpose() << " along "
        << to_string(box.direction) << ", chamber " << chamber->transpose();
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      if (!face_box(mesh, f).overlaps_interior(box.box) || !faces_against(mesh, f, box.direction))
        continue;
      const Triangle& t = mesh.faces[f];
      ASSERT_FALSE(triangle_meets_open_box(
          {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]}, box.box))
          << name << ": box " << b << " holds obstacle face " << f;
    }
    for (const Vec3& p : deep_points) {
      ASSERT_FALSE(triangle_meets_open_box({p, p, p}, box.box)) << name << ": deep point in " << b;
    }
    for (int f : c.covered_faces[b]) covered[f] = 1;
  }
  EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](char v) { return v != 0; })) << name;
}

void expect_same_boxes(const Candidates& one, const Candidates& two, const std::string& name) {
  ASSERT_EQ(one.boxes.size(), two.boxes.size()) << name;
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    ASSERT_EQ(one.boxes[i].box, two.boxes[i].box) << name << ": box " << i;
    ASSERT_EQ(one.boxes[i].direction, two.boxes[i].direction) << name << ": box " << i;
  }
}

// Grows candidates with 1 and 2 threads, checks they agree and are valid and covering.
void check_growth(const Mesh& mesh, GrowOptions options, std::optional<double> max_height,
                  const std::string& name) {
  FieldOptions field_options;
  if (max_height) field_options.max_height = MaxHeight{*max_height};
  const FieldSet fields = build_fields(mesh, field_options);
  options.exact.min_step = fields.grid.spacing();
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return grow_candidates(mesh, options, fields.deep_points, &fields);
  };
  const Candidates one = run(1);
  expect_same_boxes(one, run(2), name);
  expect_valid_covering_boxes(one, fields.deep_points, options.chamber, name);
}

TEST(ExactGrowth, EveryShapeGetsValidCoveringBoxesWhateverTheThreads) {
  for (const shapes::ShapeInfo& shape : shapes::list_shapes()) {
    const Mesh mesh = shapes::generate_shape(shape.name, {});
    check_growth(mesh, GrowOptions{}, std::nullopt, shape.name);
  }
}

TEST(ExactGrowth, ChamberAndHeightLimitsHoldOnShapes) {
  for (const std::string name : {"sphere", "torus", "stairs"}) {
    const Mesh mesh = shapes::generate_shape(name, {});
    GrowOptions options;
    // A chamber a little over half the model's extent forces several boxes.
    options.chamber = bounding_box(mesh).extent() * 0.6;
    check_growth(mesh, options, 0.1, name + " limited");
  }
}

TEST(Coverage, QueriesMatchBruteForceInIncreasingOrderWhateverTheBoxSize) {
  const Mesh mesh = shapes::generate_shape("torus", {});
  const CoverageIndex index(mesh);
  const Box all = bounding_box(mesh);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-0.1, 1.1);
  std::size_t largest = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Box box = all;  // the first trial holds every face
    for (int k = 0; k < 3 && trial > 0; ++k) {
      double a = all.lo[k] + unit(rng) * (all.hi[k] - all.lo[k]);
      double b = all.lo[k] + unit(rng) * (all.hi[k] - all.lo[k]);
      box.lo[k] = std::min(a, b);
      box.hi[k] = std::max(a, b);
    }
    std::vector<int> covered, meeting;
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      if (covers(mesh, f, box)) covered.push_back(f);
      if (face_box(mesh, f).intersects(box)) meeting.push_back(f);
    }
    EXPECT_EQ(index.covered_faces(box), covered) << trial;
    EXPECT_EQ(index.faces_meeting(box), meeting) << trial;
    largest = std::max(largest, meeting.size());
  }
  EXPECT_EQ(largest, mesh.faces.size());
}

TEST(ExactGrowth, OnePreparedSurfaceGrowsWhatEachSeedGrowsAlone) {
  const Mesh mesh = shapes::generate_shape("mushroom", {});
  GrowOptions options;
  options.exact.min_step = 0.05;
  const GrowthSurface surface = prepare_growth(mesh, options);
  const CoverageIndex coverage(surface.mesh);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    options.random_seed = seed;
    const Candidates shared = grow_candidates(surface, options, nullptr, nullptr, &coverage);
    const Candidates alone = grow_candidates(mesh, options);
    ASSERT_EQ(shared.boxes.size(), alone.boxes.size()) << seed;
    for (std::size_t i = 0; i < alone.boxes.size(); ++i) {
      EXPECT_EQ(shared.boxes[i].box, alone.boxes[i].box) << seed << " " << i;
      EXPECT_EQ(shared.boxes[i].direction, alone.boxes[i].direction);
    }
    EXPECT_EQ(shared.covered_faces, alone.covered_faces) << seed;
  }
}

TEST(ExactGrowth, TheSecondPassAddsBoxesForSparselyCoveredFaces) {
  const Mesh mesh = shapes::generate_shape("torus", {});
  const FieldSet fields = build_fields(mesh, {});
  GrowOptions options;
  options.exact.min_step = fields.grid.spacing();
  options.reseed_below = 0;
  const Candidates first = grow_candidates(mesh, options);
  EXPECT_EQ(first.stats.reseeded_faces, 0);
  options.reseed_below = 3;
  const Candidates both = grow_candidates(mesh, options);
  const auto boxes_covering = [&](const Candidates& c) {
    std::vector<int> count(mesh.faces.size(), 0);
    for (const std::vector<int>& faces : c.covered_faces) {
      for (int f : faces) ++count[f];
    }
    return count;
  };
  const std::vector<int> before = boxes_covering(first);
  const std::vector<int> after = boxes_covering(both);
  const int sparse =
      static_cast<int>(std::count_if(before.begin(), before.end(), [](int n) { return n < 3; }));
  ASSERT_GT(sparse, 0);  // else the test shows nothing
  // Pruned: a face seeds again only while fewer than 3 distinct boxes cover it.
  EXPECT_GT(both.stats.reseeded_faces, 0);
  EXPECT_LE(both.stats.reseeded_faces, sparse);
  // The first pass is unchanged: every box it grew is still a candidate, and more were added.
  for (const CandidateBox& c : first.boxes) {
    EXPECT_TRUE(std::any_of(both.boxes.begin(), both.boxes.end(), [&](const CandidateBox& b) {
      return b.box == c.box && b.direction == c.direction;
    }));
  }
  EXPECT_GT(both.boxes.size(), first.boxes.size());
  int gained = 0;
  for (std::size_t f = 0; f < before.size(); ++f) {
    EXPECT_GE(after[f], before[f]);
    gained += before[f] < 3 && after[f] > before[f] ? 1 : 0;
  }
  EXPECT_GT(gained, 0);
  check_growth(mesh, options, std::nullopt, "torus, second pass below 3");
  options.reseed_below = -1;
  EXPECT_THROW(grow_candidates(mesh, options), UsageError);
}

TEST(ExactGrowth, SharedModelsGetValidCoveringBoxesWhateverTheThreads) {
  const std::optional<std::filesystem::path> dir = test::shared_models_dir();
  if (!dir) GTEST_SKIP() << "shared models folder not found";
  const std::vector<std::pair<std::string, std::optional<double>>> models = {
      {"airplane.obj", std::nullopt},
      {"cube-spike.obj", 0.4},
      {"egea-smooth.obj", 0.1},
      {"maxplank-smooth.obj", std::nullopt},
      {"moai.obj", 0.225}};
  for (const auto& [file, height] : models) {
    check_growth(load_solid(*dir / file).mesh, GrowOptions{}, height, file);
  }
}

}  // namespace
}  // namespace hfb

#include "hfb/grow/contacts.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb {
namespace {

// A prism along y whose top is a V groove: its bottom edge, along y at z = 0.4, is the only
// place where the surface touches a plane from one side with outside space between.
Mesh grooved_prism() {
  // The caps fanned from the groove's bottom corner (the profile is star-shaped from it).
  return prism_along_y({{0, 0}, {2, 0}, {2, 1}, {1, 0.4}, {0, 1}},
                       {{3, 4, 0}, {3, 0, 1}, {3, 1, 2}});
}

TEST(Contacts, ACavityTouchesTheSixPlanesThroughItsExtremesAtOnePointEach) {
  const ConcaveContacts contacts(shapes::hollow_sphere());
  // The outer sphere's extremes are convex: the solid, not outside space, is between its faces.
  EXPECT_EQ(contacts.size(), 6U);
  // A box on the cavity's side of the plane x = -0.6 holding its lowest point in its face.
  const Box inside = test::box(-0.6, -0.3, -0.3, -0.2, 0.3, 0.3);
  EXPECT_TRUE(contacts.pinches(inside, 0, -1));
  EXPECT_FALSE(contacts.pinches_beyond(inside, 0, -1));
  // A box on the other side of that plane is not pinched, a box beside the point neither.
  const Box outside = test::box(-1, -0.3, -0.3, -0.6, 0.3, 0.3);
  EXPECT_FALSE(contacts.pinches(outside, 0, 1));
  EXPECT_TRUE(contacts.pinches_beyond(outside, 0, 1));
  EXPECT_FALSE(contacts.pinches(test::box(-0.6, 0.1, -0.3, -0.2, 0.3, 0.3), 0, -1));
  // A face a hair off the plane touches nothing.
  EXPECT_FALSE(contacts.pinches(test::box(-0.6 - 1e-9, -0.3, -0.3, -0.2, 0.3, 0.3), 0, -1));
}

TEST(Contacts, AGrooveTouchesThePlaneOfItsBottomEdgeAlongIt) {
  const Mesh prism = grooved_prism();
  const ConcaveContacts contacts(prism);
  EXPECT_EQ(contacts.size(), 1U);
  const Box above = test::box(0.5, 0.2, 0.4, 1.5, 0.8, 1.0);
  EXPECT_TRUE(contacts.pinches(above, 2, -1));
  EXPECT_TRUE(contacts.pinches_beyond(test::box(0.5, 0.2, 0.0, 1.5, 0.8, 0.4), 2, 1));
  // Touching the edge's end at the rectangle's corner counts (the block would be pinched
  // there too); a rectangle past the edge's end does not.
  EXPECT_TRUE(contacts.pinches(test::box(1.0, 1.0, 0.4, 1.5, 1.5, 1.0), 2, -1));
  EXPECT_FALSE(contacts.pinches(test::box(1.1, 0.2, 0.4, 1.5, 0.8, 1.0), 2, -1));
  // No box face in another plane is affected.
  EXPECT_FALSE(contacts.pinches(above, 0, -1));
  EXPECT_FALSE(contacts.pinches(above, 2, 1));
}

TEST(Contacts, ClearingMovesFacesOffTheGrooveBottomAndKeepsBoxesValid) {
  const Mesh prism = grooved_prism();
  const ConcaveContacts contacts(prism);
  const ObstacleSets obstacles = build_obstacle_sets(prism, 0.0, {});
  const SizeLimits limits{bounding_box(prism), std::nullopt};
  const ObstacleSet& up = obstacles[static_cast<int>(Direction::pos_z)];
  const double clearance = 1e-7;
  // A box above the edge grows a hair down (nothing faces down there but the bottom)...
  const Box above = test::box(0.5, 0.2, 0.4, 1.5, 0.8, 1.0);
  ASSERT_FALSE(up.meets_open_box(above));
  const Box lowered = clear_contacts(above, Direction::pos_z, contacts, up, limits, clearance);
  EXPECT_EQ(lowered.lo.z(), 0.4 - clearance);
  EXPECT_EQ(lowered.hi, above.hi);
  EXPECT_FALSE(up.meets_open_box(lowered));
  EXPECT_FALSE(contacts.pinches(lowered, 2, -1));
  // ... a box below it shrinks a hair.
  const Box below = test::box(0.5, 0.2, 0.0, 1.5, 0.8, 0.4);
  const Box shrunk = clear_contacts(below, Direction::pos_z, contacts, up, limits, clearance);
  EXPECT_EQ(shrunk.hi.z(), 0.4 - clearance);
  EXPECT_EQ(shrunk.lo, below.lo);
  // A box that may not grow (here: its height is the chamber's) keeps its face.
  const SizeLimits chamber{bounding_box(prism), Vec3(10, 10, 0.6)};
  ASSERT_TRUE(chamber.admits(above, Direction::pos_z));
  EXPECT_EQ(clear_contacts(above, Direction::pos_z, contacts, up, chamber, clearance), above);
}

// Faces no box covers are walls that rounding tilted only when a rounding-scale overhang
// gives them boxes: the spike's tip faces lie along the x axis exactly but fold by about 45
// degrees, so none of them is such a wall (a zero normal component said otherwise, and then
// no blunting ran), while the spiky cube turned and back is nothing but such walls.
TEST(PrepareGrowth, OnlyFacesARoundingOverhangHoldsAreTiltedWalls) {
  try {
    prepare_growth(test::diagonal_spike(), GrowOptions{});
    ADD_FAILURE() << "expected an UnseedableFacesError";
  } catch (const UnseedableFacesError& error) {
    EXPECT_EQ(error.face_boxes().size(), 2U);
    EXPECT_EQ(error.leaning(), 0);
    EXPECT_EQ(std::string(error.what()).find("rounding"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("--overhang 45"), std::string::npos) << error.what();
  }
  const Mesh tilted = test::turned_and_back(shapes::spiky_cube(), "17,-23,41");
  try {
    prepare_growth(tilted, GrowOptions{});
    ADD_FAILURE() << "expected an UnseedableFacesError";
  } catch (const UnseedableFacesError& error) {
    EXPECT_GT(error.leaning(), 0);
    EXPECT_EQ(error.leaning(), static_cast<int>(error.face_boxes().size()));
    EXPECT_NE(std::string(error.what()).find("--overhang 1e-6"), std::string::npos) << error.what();
  }
}

TEST(GrowCandidates, NoCandidateOfAHollowSphereIsPinchedByItsCavity) {
  const Mesh solid = shapes::hollow_sphere();
  const Candidates candidates = grow_candidates(solid, GrowOptions{});
  const ConcaveContacts contacts(candidates.mesh);
  EXPECT_EQ(candidates.stats.concave_contacts, 6);
  EXPECT_GT(candidates.stats.cleared_boxes, 0);
  for (const CandidateBox& c : candidates.boxes) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side : {-1, 1}) {
        EXPECT_FALSE(contacts.pinches(c.box, axis, side))
            << "axis " << axis << ", side " << side << ": " << c.box.lo.transpose() << " to "
            << c.box.hi.transpose();
      }
    }
  }
  check_growth(solid, GrowOptions{}, std::nullopt, "hollow sphere");
}

}  // namespace
}  // namespace hfb
