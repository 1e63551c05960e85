#include <algorithm>
#include <functional>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "hfb/grow/grow.hpp"
#include "hfb/resolve/graph.hpp"
#include "hfb/resolve/snap.hpp"
#include "hfb/resolve/split.hpp"

namespace hfb {
namespace {

Digraph random_graph(std::mt19937_64& rng, int n, double density) {
  std::bernoulli_distribution edge(density);
  Digraph g(n);
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      if (u != v && edge(rng)) g[u].push_back(v);
    }
  }
  return g;
}

// Every elementary cycle by brute force: simple paths from each start to itself through
// larger vertices only, so each cycle is found once, from its smallest vertex.
std::set<std::vector<int>> brute_force_cycles(const Digraph& g) {
  std::set<std::vector<int>> cycles;
  std::vector<int> path;
  std::vector<char> on_path(g.size(), 0);
  std::function<void(int, int)> walk = [&](int start, int u) {
    for (int v : g[u]) {
      if (v == start) cycles.insert(path);
      if (v > start && !on_path[v]) {
        on_path[v] = 1;
        path.push_back(v);
        walk(start, v);
        path.pop_back();
        on_path[v] = 0;
      }
    }
  };
  for (int s = 0; s < static_cast<int>(g.size()); ++s) {
    path = {s};
    on_path[s] = 1;
    walk(s, s);
    on_path[s] = 0;
  }
  return cycles;
}

// A cycle rotated to start at its smallest vertex.
std::vector<int> canonical(std::vector<int> cycle) {
  std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
  return cycle;
}

TEST(Cycles, EnumerationMatchesBruteForceOnRandomGraphs) {
  std::mt19937_64 rng(1);
  int total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Digraph g = random_graph(rng, 2 + trial % 7, 0.15 + 0.05 * (trial % 6));
    const auto expected = brute_force_cycles(g);
    std::set<std::vector<int>> found;
    for (const auto& c : elementary_cycles(g, 1000000)) {
      EXPECT_TRUE(found.insert(canonical(c)).second) << "cycle reported twice";
    }
    EXPECT_EQ(found, expected) << "trial " << trial;
    total += static_cast<int>(expected.size());
  }
  EXPECT_GT(total, 200);  // the sample has plenty of cycles
}

TEST(Cycles, EnumerationStopsAtTheCap) {
  Digraph complete(6);
  for (int u = 0; u < 6; ++u) {
    for (int v = 0; v < 6; ++v) {
      if (u != v) complete[u].push_back(v);
    }
  }
  EXPECT_EQ(elementary_cycles(complete, 10).size(), 10u);
  EXPECT_EQ(elementary_cycles(complete, 1000000).size(), brute_force_cycles(complete).size());
}

TEST(Cycles, EdgesOnCyclesAreTheEdgesOfElementaryCycles) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Digraph g = random_graph(rng, 3 + trial % 6, 0.2);
    std::set<std::pair<int, int>> expected;
    for (const auto& c : brute_force_cycles(g)) {
      for (std::size_t i = 0; i < c.size(); ++i) expected.emplace(c[i], c[(i + 1) % c.size()]);
    }
    const auto edges = edges_on_cycles(g);
    const std::set<std::pair<int, int>> found(edges.begin(), edges.end());
    EXPECT_EQ(found, expected);
  }
}

TEST(Order, ReverseTopologicalOrderRespectsEdgesAndPrefersSmallVertices) {
  // 0 -> 1 means 1 must come before 0.
  const Digraph g = {{1, 2}, {3}, {3}, {}};
  const std::vector<double> size = {1, 5, 2, 9};
  const auto order =
      reverse_topological_order(g, [&](int v, const std::vector<int>&) { return size[v]; });
  ASSERT_EQ(order, (std::vector<int>{3, 2, 1, 0}));
  // The size may depend on what is ordered: here vertex 2 grows once 3 is placed.
  const auto dynamic = reverse_topological_order(g, [&](int v, const std::vector<int>& done) {
    return v == 2 && !done.empty() ? 100.0 : size[v];
  });
  ASSERT_EQ(dynamic, (std::vector<int>{3, 1, 2, 0}));
  EXPECT_TRUE(reverse_topological_order({{1}, {0}}, [](int, const std::vector<int>&) {
                return 0.0;
              }).empty());
}

TEST(Order, RandomDagsGiveValidOrders) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 10;
    Digraph g(n);
    for (int u = 0; u < n; ++u) {
      for (int v = u + 1; v < n; ++v) {
        if (rng() % 3 == 0) g[u].push_back(v);
      }
    }
    const auto order =
        reverse_topological_order(g, [](int v, const std::vector<int>&) { return -v; });
    ASSERT_EQ(static_cast<int>(order.size()), n);
    std::vector<int> position(n);
    for (int i = 0; i < n; ++i) position[order[i]] = i;
    for (int u = 0; u < n; ++u) {
      for (int v : g[u]) EXPECT_LT(position[v], position[u]);
    }
  }
}

double total_volume(const std::vector<Box>& boxes) {
  double v = 0.0;
  for (const Box& b : boxes) v += b.volume();
  return v;
}

TEST(Split, PiecesTileB2MinusB1AndAvoidB1) {
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> coordinate(0, 6);
  int split_cases = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Box b1, b2;
    for (int k = 0; k < 3; ++k) {
      int a = coordinate(rng), b = coordinate(rng), c = coordinate(rng), d = coordinate(rng);
      if (a == b || c == d) {
        b = a + 1;
        d = c + 1;
      }
      b1.lo[k] = std::min(a, b), b1.hi[k] = std::max(a, b);
      b2.lo[k] = std::min(c, d), b2.hi[k] = std::max(c, d);
    }
    if (!b1.overlaps_interior(b2)) continue;
    ++split_cases;
    const Direction d = all_directions[trial % 6];
    for (int first = 0; first < 3; ++first) {
      if (first == axis_of(d)) continue;
      const auto pieces = split_around(b2, b1, d, first);
      // Disjoint, inside b2, away from b1, and together b2 minus b1.
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        EXPECT_FALSE(pieces[i].empty());
        EXPECT_FALSE(pieces[i].overlaps_interior(b1));
        EXPECT_EQ(pieces[i].intersection(b2), pieces[i]);
        for (std::size_t j = i + 1; j < pieces.size(); ++j) {
          EXPECT_FALSE(pieces[i].overlaps_interior(pieces[j]));
        }
      }
      EXPECT_DOUBLE_EQ(total_volume(pieces), b2.volume() - b2.intersection(b1).volume());
      EXPECT_LE(pieces.size(), 6u);
    }
  }
  EXPECT_GT(split_cases, 200);
}

}  // namespace
}  // namespace hfb

#include "hfb/field/depth.hpp"
#include "hfb/resolve/conflict.hpp"
#include "hfb/resolve/resolve.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb {
namespace {

// The material of a solid that fills `solid` exactly, as a cumulative measure.
MaterialVolume box_material(const Box& solid) {
  return {[solid](const Vec3& p) { return Box{solid.lo, p.cwiseMin(solid.hi)}.volume(); }, 1.0};
}

// A box from fractions of the solid's bounding box.
Box part(const Box& whole, const Vec3& from, const Vec3& to) {
  const Vec3 e = whole.extent();
  return {whole.lo + from.cwiseProduct(e), whole.lo + to.cwiseProduct(e)};
}

TEST(Material, AThinBoxHoldsMaterialWhenItsMidPlaneMeetsTheSolid) {
  const Mesh sphere = shapes::sphere();  // radius 1
  const MaterialProbe material(sphere);
  // Slivers 0.01 thick (thinnest along x, y or z), inside, across the surface and outside.
  EXPECT_TRUE(material.mid_plane_meets_interior({Vec3(0.2, -0.3, -0.3), Vec3(0.21, 0.3, 0.3)}));
  EXPECT_TRUE(material.mid_plane_meets_interior({Vec3(-0.3, 0.5, -0.3), Vec3(0.3, 0.51, 0.3)}));
  EXPECT_TRUE(material.mid_plane_meets_interior({Vec3(-0.5, -0.5, 0.7), Vec3(0.5, 0.5, 0.71)}));
  EXPECT_TRUE(material.mid_plane_meets_interior({Vec3(-0.3, -0.3, 0.95), Vec3(0.3, 0.3, 0.96)}));
  EXPECT_FALSE(material.mid_plane_meets_interior({Vec3(-0.3, -0.3, 1.1), Vec3(0.3, 0.3, 1.11)}));
  EXPECT_FALSE(material.mid_plane_meets_interior({Vec3(0.9, 0.9, -0.3), Vec3(0.91, 1.2, 0.3)}));
}

TEST(Conflicts, BoxesWhoseTopsAreLevelDoNotConflict) {  // Fig. 7a
  const Mesh solid = shapes::box({.size_x = 3, .size_y = 1, .size_z = 1});
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  const PlacedBox a{part(bb, {0, 0, 0}, {2.0 / 3, 1, 1}), Direction::pos_z};
  const PlacedBox b{part(bb, {1.0 / 3, 0, 0}, {1, 1, 1}), Direction::pos_z};
  EXPECT_FALSE(conflicts(a, b, material));
  EXPECT_FALSE(conflicts(b, a, material));
}

TEST(Conflicts, AShelfWithMaterialAboveConflictsOneWay) {  // Fig. 7b
  // An L standing up: a foot along x and an upright on its left.
  const Mesh solid = shapes::l_shape({.width = 2, .height = 2, .depth = 1, .thickness = 0.5});
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  // b1, milled along +x, holds the lower half of the upright; b2, milled along +z, the whole L.
  const PlacedBox b1{part(bb, {0, 0, 0}, {0.25, 1, 0.5}), Direction::pos_x};
  const PlacedBox b2{bb, Direction::pos_z};
  // b1's top face (z = half height) is inside b2 with the upright's material above it.
  EXPECT_TRUE(conflicts(b1, b2, material));
  // b2 spans b1 completely across x: subtracting b2 from b1 leaves nothing to conflict with.
  EXPECT_FALSE(conflicts(b2, b1, material));
  // Without material above (b1 reaching only to the foot's top), no conflict.
  const PlacedBox low{part(bb, {0.25, 0, 0}, {0.75, 1, 0.25}), Direction::pos_x};
  EXPECT_FALSE(conflicts(low, b2, material));
}

TEST(Conflicts, CrossingBoxesConflictBothWaysAndResolutionSplitsOne) {  // Fig. 7c
  const Mesh solid = shapes::box({.size_x = 2, .size_y = 2, .size_z = 2});
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  const PlacedBox up{part(bb, {0, 0, 0}, {0.5, 0.5, 1}), Direction::pos_z};
  const PlacedBox side{part(bb, {0, 0.25, 0}, {1, 1, 0.5}), Direction::pos_x};
  EXPECT_TRUE(conflicts(up, side, material));
  EXPECT_TRUE(conflicts(side, up, material));
  const MaterialVolume volume = box_material(bb);
  const ResolveResult result = resolve_overlaps({up, side}, material, volume);
  EXPECT_EQ(result.stats.cycles, 1u);
  EXPECT_EQ(result.stats.splits, 1);
  EXPECT_GT(result.order.size(), 2u);
  // In the order found, no box conflicts with a box before it.
  for (std::size_t j = 0; j < result.order.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const PlacedBox earlier{result.order[i].box, result.order[i].direction};
      const PlacedBox later{result.order[j].box, result.order[j].direction};
      EXPECT_FALSE(conflicts(earlier, later, material)) << i << " before " << j;
    }
  }
}

// A box inside `bounds` with random corners and a random direction.
PlacedBox random_placed_box(std::mt19937_64& rng, const Box& bounds) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Vec3 a, b;
  for (int axis = 0; axis < 3; ++axis) {
    a[axis] = unit(rng);
    b[axis] = unit(rng);
  }
  return PlacedBox{part(bounds, a.cwiseMin(b), a.cwiseMax(b)),
                   all_directions[static_cast<std::size_t>(rng() % 6)]};
}

TEST(Conflicts, TheCachedGraphIsTheGraphOfThePairwiseTestsAsBoxesChange) {
  const Mesh solid = shapes::sphere();
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  std::mt19937_64 rng(5);
  const auto random_box = [&] { return random_placed_box(rng, bb); };
  std::vector<PlacedBox> boxes(30);
  for (PlacedBox& b : boxes) b = random_box();
  ConflictCache cache(material);
  int edges = 0;
  for (int round = 0; round < 4; ++round) {
    const Digraph graph = conflict_graph(boxes, cache);
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i) {
      std::vector<int> expected;
      for (int j = 0; j < static_cast<int>(boxes.size()); ++j) {
        if (i != j && conflicts(boxes[i], boxes[j], material)) expected.push_back(j);
      }
      EXPECT_EQ(graph[i], expected) << "round " << round << ", box " << i;
      edges += static_cast<int>(expected.size());
    }
    // As after a split: boxes replaced and added; the answers kept must not be stale.
    for (int k = 0; k < 5; ++k) boxes[rng() % boxes.size()] = random_box();
    boxes.push_back(random_box());
  }
  EXPECT_GT(edges, 0);
}

TEST(Conflicts, ReplacingANodeGivesTheGraphOfTheNewBoxes) {
  const Mesh solid = shapes::sphere();
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  std::mt19937_64 rng(11);
  const auto random_box = [&] { return random_placed_box(rng, bb); };
  std::vector<PlacedBox> boxes(25);
  for (PlacedBox& b : boxes) b = random_box();
  ConflictCache cache(material);
  Digraph graph = conflict_graph(boxes, cache);
  int edges = 0;
  for (int split = 0; split < 12; ++split) {
    // As a split leaves them: one box erased (the first, the last or one between), pieces
    // appended.
    const int removed = static_cast<int>(split % 3 == 0 ? 0 : rng() % boxes.size());
    boxes.erase(boxes.begin() + removed);
    for (int k = 0, pieces = 1 + static_cast<int>(rng() % 4); k < pieces; ++k)
      boxes.push_back(random_box());
    replace_conflict_node(graph, removed, boxes, cache);
    ConflictCache fresh(material);
    EXPECT_EQ(graph, conflict_graph(boxes, fresh)) << "split " << split;
    for (const auto& out : graph) edges += static_cast<int>(out.size());
  }
  EXPECT_GT(edges, 0);
}

TEST(Resolve, OrderTakesTheSmallestAvailableBlockFirst) {  // Fig. 9
  const Mesh solid = shapes::box({.size_x = 4, .size_y = 1, .size_z = 1});
  const Box bb = bounding_box(solid);
  const MaterialProbe material(solid);
  const MaterialVolume volume = box_material(bb);
  // Three level boxes along x, no conflicts: the smallest remaining block goes first.
  const std::vector<PlacedBox> boxes = {{part(bb, {0, 0, 0}, {0.6, 1, 1}), Direction::pos_z},
                                        {part(bb, {0.5, 0, 0}, {0.7, 1, 1}), Direction::pos_z},
                                        {part(bb, {0.4, 0, 0}, {1, 1, 1}), Direction::pos_z}};
  const ResolveResult result = resolve_overlaps(boxes, material, volume);
  ASSERT_EQ(result.order.size(), 3u);
  // Box 1 is the smallest (0.8); then box 2 keeps 1.6 of its 2.4 and box 0 keeps 2.0.
  EXPECT_EQ(result.order[0].source, 1);
  EXPECT_EQ(result.order[1].source, 2);
  EXPECT_EQ(result.order[2].source, 0);
  EXPECT_EQ(result.stats.conflict_edges, 0);
}

// What snapping needs for a solid: its obstacles (no height limit), domain and coverage.
struct SnapSetup {
  explicit SnapSetup(Mesh m)
      : mesh(std::move(m)),
        obstacles(build_obstacle_sets(mesh, 0.0, {})),
        limits{bounding_box(mesh), std::nullopt},
        coverage(mesh),
        context{mesh, obstacles, limits, coverage} {}
  Mesh mesh;
  ObstacleSets obstacles;
  SizeLimits limits;
  CoverageIndex coverage;
  SnapContext context;
};

std::set<int> covered_by_any(const std::vector<PlacedBox>& boxes, const CoverageIndex& coverage) {
  std::set<int> faces;
  for (const PlacedBox& b : boxes) {
    for (int f : coverage.covered_faces(b.box)) faces.insert(f);
  }
  return faces;
}

TEST(Snap, CloseParallelFacesAreMadeToTouch) {  // 4.4
  const SnapSetup s(shapes::box({.size_x = 4, .size_y = 1, .size_z = 1}));
  const Box bb = s.limits.domain;
  std::vector<PlacedBox> boxes = {{part(bb, {0, 0, 0}, {0.5, 1, 1}), Direction::pos_z},
                                  {part(bb, {0.525, 0, 0}, {1, 1, 1}), Direction::pos_z}};
  const SnapStats far = snap_and_shrink(boxes, s.context, {.distance = 0.05, .shrink = true});
  EXPECT_EQ(far.snapped, 0);  // the gap is 0.1 model units
  const SnapStats near = snap_and_shrink(boxes, s.context, {.distance = 0.2, .shrink = true});
  EXPECT_EQ(near.snapped, 1);
  EXPECT_EQ(boxes[0].box.hi.x(), boxes[1].box.lo.x());
}

TEST(Snap, AMoveThatWouldSwallowAnObstacleIsRefused) {
  // Mushroom: stem |x|, |y| <= 0.3 up to z = 1, flat cap |x|, |y| <= 0.8 from z = 1 to 1.5.
  const SnapSetup s(shapes::mushroom({.dome_height = 0.0}));
  // The column over the stem, milled along +z: valid, the cap's underside only touches it.
  const PlacedBox column{{Vec3(-0.3, -0.3, 0), Vec3(0.3, 0.3, 1.5)}, Direction::pos_z};
  // The cap's right part, milled along -z, 0.1 to the right of the column.
  const PlacedBox cap{{Vec3(0.4, -0.8, 1), Vec3(0.8, 0.8, 1.5)}, Direction::neg_z};
  std::vector<PlacedBox> boxes = {column, cap};
  const SnapStats stats = snap_and_shrink(boxes, s.context, {.distance = 0.2, .shrink = false});
  // Widening the column would put the cap's underside (facing against +z) inside it, so the
  // cap moves instead.
  EXPECT_EQ(stats.snapped, 1);
  EXPECT_EQ(boxes[0].box.hi.x(), 0.3);
  EXPECT_EQ(boxes[1].box.lo.x(), 0.3);
}

TEST(Snap, ShrinkingRemovesOverlapsAndKeepsCoverage) {
  const SnapSetup s(shapes::torus({}));
  GrowOptions options;
  const Candidates candidates = grow_candidates(s.mesh, options, {}, nullptr);
  std::vector<PlacedBox> boxes;
  for (const CandidateBox& c : candidates.boxes) boxes.push_back({c.box, c.direction});
  const SnapSetup grown(candidates.mesh);
  const std::set<int> before = covered_by_any(boxes, grown.coverage);
  const SnapStats stats = snap_and_shrink(boxes, grown.context, {.distance = 0.0, .shrink = true});
  EXPECT_GT(stats.shrunk, 0);
  EXPECT_EQ(covered_by_any(boxes, grown.coverage), before);
  for (const PlacedBox& b : boxes) {
    EXPECT_FALSE(grown.obstacles[static_cast<int>(b.direction)].meets_open_box(b.box));
  }
}

}  // namespace
}  // namespace hfb

namespace hfb {
namespace {

// Every box of the order is free of conflicts with the boxes before it.
void expect_valid_order(const std::vector<ResolvedBox>& order, const MaterialProbe& material) {
  for (std::size_t j = 0; j < order.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      EXPECT_FALSE(conflicts({order[i].box, order[i].direction}, {order[j].box, order[j].direction},
                             material))
          << i << " before " << j;
    }
  }
}

TEST(Measure, PiecesVolumeAndNarrowFeaturesOfARegion) {
  const Box whole{Vec3(0, 0, 0), Vec3(10, 1, 1)};
  const MaterialVolume volume = box_material(whole);
  // A middle box cut out: two pieces; a box cut out near the end leaves a narrow strip.
  const RegionMeasure halves = measure_region(whole, {{Vec3(4, 0, 0), Vec3(6, 1, 1)}}, volume);
  EXPECT_EQ(halves.pieces, 2);
  EXPECT_DOUBLE_EQ(halves.volume, 8.0);
  EXPECT_DOUBLE_EQ(halves.smallest_piece, 4.0);
  EXPECT_DOUBLE_EQ(halves.narrowest, 4.0);
  const RegionMeasure strip = measure_region(whole, {{Vec3(0.25, 0, 0), Vec3(10, 1, 1)}}, volume);
  EXPECT_EQ(strip.pieces, 1);
  EXPECT_DOUBLE_EQ(strip.narrowest, 0.25);
  EXPECT_TRUE(is_poor(strip, {.tiny_volume = 0.0, .narrow_width = 0.5}));
  EXPECT_FALSE(is_poor(halves, {.tiny_volume = 1.0, .narrow_width = 0.5}));
  EXPECT_TRUE(is_poor(halves, {.tiny_volume = 5.0, .narrow_width = 0.0}));
  // The box's own thinness is not a feature of the subtraction.
  EXPECT_EQ(measure_region(whole, {}, volume).narrowest, std::numeric_limits<double>::infinity());
}

// A random box with integer corners in [0, n]^3 and a positive extent along every axis.
Box random_lattice_box(std::mt19937_64& rng, int n) {
  std::uniform_int_distribution<int> coordinate(0, n);
  Box b;
  for (int a = 0; a < 3; ++a) {
    int lo = coordinate(rng), hi = coordinate(rng);
    if (lo > hi) std::swap(lo, hi);
    if (lo == hi) hi == n ? --lo : ++hi;
    b.lo[a] = lo;
    b.hi[a] = hi;
  }
  return b;
}

// measure_region worked out on the unit cells of the lattice instead of the arrangement's cells.
RegionMeasure measure_on_unit_cells(const Box& box, const std::vector<Box>& removed,
                                    const MaterialVolume& volume) {
  const Eigen::Vector3i lo = box.lo.cast<int>(), count = box.extent().cast<int>();
  const auto index = [&](const Eigen::Vector3i& at) {
    return at.x() + count.x() * (at.y() + count.y() * at.z());
  };
  const auto position = [&](int c) {
    return Eigen::Vector3i(c % count.x(), (c / count.x()) % count.y(), c / (count.x() * count.y()));
  };
  const int total = count.prod();
  std::vector<char> kept(total);
  std::vector<double> material(total);
  for (int c = 0; c < total; ++c) {
    const Eigen::Vector3i at = position(c);
    const Vec3 cell_lo = (lo + at).cast<double>();
    const Box cell{cell_lo, cell_lo + Vec3::Ones()};
    kept[c] = std::none_of(removed.begin(), removed.end(),
                           [&](const Box& r) { return r.contains(cell.center()); });
    material[c] = kept[c] ? volume(cell) : 0.0;
  }
  RegionMeasure m;
  std::vector<char> seen(total, 0);
  for (int c = 0; c < total; ++c) {
    m.volume += material[c];
    if (material[c] <= 0.0 || seen[c]) continue;
    double piece = 0.0;  // flood fill over face neighbours holding material
    std::vector<int> stack = {c};
    seen[c] = 1;
    while (!stack.empty()) {
      const int d = stack.back();
      stack.pop_back();
      piece += material[d];
      const Eigen::Vector3i at = position(d);
      for (int a = 0; a < 3; ++a) {
        for (int step : {-1, 1}) {
          Eigen::Vector3i next = at;
          next[a] += step;
          if (next[a] < 0 || next[a] >= count[a]) continue;
          const int n = index(next);
          if (material[n] > 0.0 && !seen[n]) stack.push_back(n), seen[n] = 1;
        }
      }
    }
    m.smallest_piece = m.pieces == 0 ? piece : std::min(m.smallest_piece, piece);
    ++m.pieces;
  }
  for (int c = 0; c < total; ++c) {  // runs of kept cells along each axis, from their start
    const Eigen::Vector3i at = position(c);
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3i before = at;
      --before[a];
      if (!kept[c] || (at[a] > 0 && kept[index(before)])) continue;
      Eigen::Vector3i end = at;
      bool holds = false;
      for (; end[a] < count[a] && kept[index(end)]; ++end[a])
        holds = holds || material[index(end)] > 0.0;
      if (holds && (at[a] > 0 || end[a] < count[a])) {
        m.narrowest = std::min(m.narrowest, static_cast<double>(end[a] - at[a]));
      }
    }
  }
  return m;
}

TEST(Measure, MatchesTheUnitCellsOfALatticeOnRandomRegions) {
  // Boxes on an integer lattice, a solid between half-integers: every arrangement cell is a
  // union of unit cells, so the unit cells give the same pieces, volumes and widths.
  std::mt19937_64 rng(7);
  const MaterialVolume volume = box_material({Vec3(0.5, 1.5, 0.5), Vec3(5.5, 5.5, 4.5)});
  for (int trial = 0; trial < 300; ++trial) {
    const Box box = random_lattice_box(rng, 6);
    std::vector<Box> removed;
    for (int r = static_cast<int>(rng() % 6); r > 0; --r)
      removed.push_back(random_lattice_box(rng, 6));
    const RegionMeasure expected = measure_on_unit_cells(box, removed, volume);
    const RegionMeasure m = measure_region(box, removed, volume);
    ASSERT_EQ(m.pieces, expected.pieces) << "trial " << trial;
    EXPECT_NEAR(m.volume, expected.volume, 1e-12) << "trial " << trial;
    EXPECT_NEAR(m.smallest_piece, expected.smallest_piece, 1e-12) << "trial " << trial;
    EXPECT_EQ(m.narrowest, expected.narrowest) << "trial " << trial;
  }
}

TEST(Measure, TheGridsCumulativeMaterialGivesExactlyItsBoxVolumes) {
  // decompose measures regions with MaterialGrid::cells_below over shared corners; a box must
  // get exactly what MaterialGrid::volume gives it alone.
  const Mesh solid = shapes::sphere();
  const MaterialGrid grid(solid, make_grid(solid, {}));
  const MaterialVolume volume{[&](const Vec3& p) { return grid.cells_below(p); },
                              grid.cell_volume()};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-1.3, 1.3);
  for (int trial = 0; trial < 200; ++trial) {
    Box b;
    for (int a = 0; a < 3; ++a) {
      const double x = coordinate(rng), y = coordinate(rng);
      b.lo[a] = std::min(x, y);
      b.hi[a] = std::max(x, y);
    }
    EXPECT_EQ(volume(b), grid.volume(b)) << "trial " << trial;
  }
  EXPECT_GT(volume(bounding_box(solid)), 4.0);  // the unit sphere: 4.19
}

TEST(Resolve, ACycleThroughThreeBoxesCostsASplit) {  // Fig. 8
  // A pinwheel: each box's face reaches into the next one's milling range, around the cycle
  // x -> y -> z; no pair conflicts both ways, yet no order avoids a split.
  const Mesh solid = shapes::box({.size_x = 4, .size_y = 4, .size_z = 4});
  const MaterialProbe material(solid);
  const Box bb = bounding_box(solid);
  const MaterialVolume volume = box_material(bb);
  const PlacedBox a{{Vec3(0, 0, 1), Vec3(4, 2, 4)}, Direction::pos_x};
  const PlacedBox b{{Vec3(1, 0, 0), Vec3(4, 4, 2)}, Direction::pos_y};
  const PlacedBox c{{Vec3(0, 1, 0), Vec3(2, 4, 4)}, Direction::pos_z};
  EXPECT_TRUE(conflicts(a, b, material));
  EXPECT_TRUE(conflicts(b, c, material));
  EXPECT_TRUE(conflicts(c, a, material));
  EXPECT_FALSE(conflicts(b, a, material));
  EXPECT_FALSE(conflicts(c, b, material));
  EXPECT_FALSE(conflicts(a, c, material));
  const ResolveResult result = resolve_overlaps({a, b, c}, material, volume);
  EXPECT_EQ(result.stats.cycles, 1u);
  EXPECT_EQ(result.stats.splits, 1);
  EXPECT_GT(result.order.size(), 3u);
  expect_valid_order(result.order, material);
}

// Fig. 10: b0 and b2 side by side, b1 across the gap between them and deeper along y.
struct Figure10 {
  explicit Figure10(double b0_from, double b2_to)
      : solid(shapes::box({.size_x = 10, .size_y = 3, .size_z = 1})),
        material(solid),
        boxes{{{Vec3(b0_from, 0, 0), Vec3(4.9, 1, 1)}, Direction::pos_z},
              {{Vec3(4, 0, 0), Vec3(6, 3, 1)}, Direction::pos_z},
              {{Vec3(5.1, 0, 0), Vec3(b2_to, 1, 1)}, Direction::pos_z}} {}
  ResolveResult resolve(bool reorder) const {
    const Box bb = bounding_box(solid);
    const MaterialVolume volume = box_material(bb);
    ResolveOptions options;
    options.tiny_volume = 0.0;
    options.narrow_width = 0.5;
    options.reorder = reorder;
    return resolve_overlaps(boxes, material, volume, options);
  }
  Mesh solid;
  MaterialProbe material;
  std::vector<PlacedBox> boxes;
};

std::vector<int> sources(const ResolveResult& r) {
  std::vector<int> s;
  for (const ResolvedBox& b : r.order) s.push_back(b.source);
  return s;
}

TEST(Reorder, ANarrowBlockIsMovedAheadOfTheBoxesThatNarrowIt) {  // Fig. 10
  const Figure10 fig(0.0, 10.0);
  // Smallest first puts b1 last, where it keeps only a strip 0.2 wide between b0 and b2.
  const ResolveResult plain = fig.resolve(false);
  EXPECT_EQ(sources(plain), (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(plain.stats.poor_blocks, 1);
  const ResolveResult modified = fig.resolve(true);
  EXPECT_EQ(modified.stats.reordered, 1);
  EXPECT_EQ(modified.stats.poor_blocks, 0);
  EXPECT_NE(modified.order.back().source, 1);
  expect_valid_order(modified.order, fig.material);
}

TEST(Reorder, AMoveAheadOfOneBoxSufficesWhenMovingAheadOfAllNarrowsAnother) {
  // b0 is short: ahead of it, b1 would leave b0 a strip of 0.2; ahead of b2 only, all is well.
  const Figure10 fig(3.8, 10.0);
  const ResolveResult r = fig.resolve(true);
  EXPECT_EQ(sources(r), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.stats.poor_blocks, 0);
}

TEST(Reorder, AMoveThatOnlyShiftsTheNarrowFeatureIsRolledBack) {
  // Both neighbours short: any move of b1 ahead narrows one of them instead.
  const Figure10 fig(3.8, 6.2);
  const ResolveResult r = fig.resolve(true);
  EXPECT_EQ(r.stats.reordered, 0);
  EXPECT_EQ(r.order.back().source, 1);
  EXPECT_EQ(r.stats.poor_blocks, 1);
}

TEST(Merge, TwoAdjacentBoxesWithTheSameDirectionBecomeOne) {  // 4.4, post-processing
  const SnapSetup s(shapes::box({.size_x = 4, .size_y = 1, .size_z = 1}));
  const MaterialProbe material(s.mesh);
  const Box bb = s.limits.domain;
  const MaterialVolume volume = box_material(bb);
  const std::vector<PlacedBox> boxes = {{part(bb, {0, 0, 0}, {0.5, 1, 1}), Direction::pos_z},
                                        {part(bb, {0.5, 0, 0}, {1, 1, 1}), Direction::pos_z},
                                        {part(bb, {0.75, 0, 0}, {1, 1, 1}), Direction::pos_x}};
  ResolveOptions options;
  options.snap.distance = 0.0;
  options.snap.shrink = false;
  const ResolveResult r = resolve_overlaps(boxes, material, volume, options, &s.context);
  EXPECT_EQ(r.stats.merged, 1);
  ASSERT_EQ(r.order.size(), 2u);
  const auto merged = std::find_if(r.order.begin(), r.order.end(), [](const ResolvedBox& b) {
    return b.direction == Direction::pos_z;
  });
  ASSERT_NE(merged, r.order.end());
  EXPECT_EQ(merged->box, bb);
  expect_valid_order(r.order, material);
  options.merge = false;
  EXPECT_EQ(resolve_overlaps(boxes, material, volume, options, &s.context).order.size(), 3u);
}

TEST(Merge, AMergeThatWouldSwallowAnOverhangIsRefused) {
  // Mushroom with a flat cap: the column over the stem and the cap's right part, both +z;
  // their bounding box would hold the cap's underside, which faces down.
  const SnapSetup s(shapes::mushroom({.dome_height = 0.0}));
  const MaterialProbe material(s.mesh);
  const MaterialVolume volume = box_material(s.limits.domain);
  const PlacedBox column{{Vec3(-0.3, -0.3, 0), Vec3(0.3, 0.3, 1.5)}, Direction::pos_z};
  const PlacedBox cap{{Vec3(0.3, -0.8, 1), Vec3(0.8, 0.8, 1.5)}, Direction::pos_z};
  ResolveOptions options;
  options.snap.distance = 0.0;
  options.snap.shrink = false;
  const ResolveResult r = resolve_overlaps({column, cap}, material, volume, options, &s.context);
  EXPECT_EQ(r.stats.merged, 0);
  EXPECT_EQ(r.order.size(), 2u);
}

}  // namespace
}  // namespace hfb

namespace hfb {
namespace {

TEST(Merge, ALowerBaseIsRaisedWhenWhatItGivesUpCarriesNoUncoveredSurface) {
  // Flat-capped mushroom: the column over the stem and the cap's right part, milled along +z;
  // the rest of the cap in three boxes milled along -z, +y and -y. The bounding box of the two +z
  // boxes would hold the cap's underside, so the column's base must be raised to the cap's.
  const SnapSetup s(shapes::mushroom({.dome_height = 0.0}));
  const MaterialProbe material(s.mesh);
  const MaterialVolume volume = box_material(s.limits.domain);
  const auto box = [](Vec3 lo, Vec3 hi, Direction d) { return PlacedBox{{lo, hi}, d}; };
  std::vector<PlacedBox> boxes = {box({-0.3, -0.3, 0}, {0.3, 0.3, 1.5}, Direction::pos_z),
                                  box({0.3, -0.8, 1}, {0.8, 0.8, 1.5}, Direction::pos_z),
                                  box({-0.8, -0.8, 1}, {-0.3, 0.8, 1.5}, Direction::neg_z),
                                  box({-0.3, 0.3, 1}, {0.3, 0.8, 1.5}, Direction::pos_y),
                                  box({-0.3, -0.8, 1}, {0.3, -0.3, 1.5}, Direction::neg_y)};
  ResolveOptions options;
  options.snap.distance = 0.0;
  options.snap.shrink = false;
  const auto column_kept = [](const ResolveResult& r) {
    return std::any_of(r.order.begin(), r.order.end(), [](const ResolvedBox& b) {
      return b.direction == Direction::pos_z && b.box.lo.z() == 0.0;
    });
  };
  // Without a box for the stem, raising the column's base would give up the stem's sides.
  EXPECT_TRUE(column_kept(resolve_overlaps(boxes, material, volume, options, &s.context)));
  boxes.push_back(box({-0.3, -0.3, 0}, {0.3, 0.3, 1}, Direction::neg_x));
  const ResolveResult r = resolve_overlaps(boxes, material, volume, options, &s.context);
  EXPECT_FALSE(column_kept(r));
  const Box raised{Vec3(-0.3, -0.8, 1), Vec3(0.8, 0.8, 1.5)};
  EXPECT_TRUE(std::any_of(r.order.begin(), r.order.end(), [&](const ResolvedBox& b) {
    return b.direction == Direction::pos_z && b.box == raised;
  }));
  expect_valid_order(r.order, material);
}

}  // namespace
}  // namespace hfb

#include "hfb/cover/cover.hpp"
#include "hfb/field/grid.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/resolve/improve.hpp"

namespace hfb {
namespace {

// The obstacle lies in the closed box of a box before p and not in that box's face looking
// along p's direction: cut away with that box (the statement of improve.cpp's rule, checked
// here against every earlier box).
bool cut_away_before(const Corners& obstacle, const std::vector<ResolvedBox>& order, int p) {
  const Direction d = order[p].direction;
  const int axis = axis_of(d);
  for (int k = 0; k < p; ++k) {
    const Box& earlier = order[k].box;
    const double face = sign_of(d) > 0 ? earlier.hi[axis] : earlier.lo[axis];
    const bool inside = std::all_of(obstacle.begin(), obstacle.end(),
                                    [&](const Vec3& c) { return earlier.contains(c); });
    const bool in_face = std::all_of(obstacle.begin(), obstacle.end(),
                                     [&](const Vec3& c) { return c[axis] == face; });
    if (inside && !in_face) return true;
  }
  return false;
}

// A candidate set grown and covered on a shape, with what resolving it needs.
struct GrownSet {
  explicit GrownSet(const Mesh& shape)
      : grid(make_grid(shape, {})),
        candidates(grow_candidates(shape, growth(grid))),
        cells(candidates.mesh, grid),
        volume{[this](const Vec3& p) { return cells.cells_below(p); }, cells.cell_volume()},
        material(candidates.mesh),
        coverage(candidates.mesh),
        limits{bounding_box(candidates.mesh), std::nullopt},
        snap{candidates.mesh, candidates.obstacles, limits, coverage} {
    for (int i : cover_candidates(candidates).chosen)
      placed.push_back({candidates.boxes[i].box, candidates.boxes[i].direction});
  }
  GrownSet(const GrownSet&) = delete;  // its members refer to each other
  GrownSet& operator=(const GrownSet&) = delete;
  static GrowOptions growth(const Grid& grid) {
    GrowOptions grow;
    grow.exact.min_step = grid.spacing();
    return grow;
  }
  [[nodiscard]] ResolveResult resolve(ResolveOptions options = {}) const {
    return resolve_overlaps(placed, material, volume, options.with_grid_defaults(grid.spacing()),
                            &snap);
  }

  Grid grid;
  Candidates candidates;
  MaterialGrid cells;
  MaterialVolume volume;
  MaterialProbe material;
  CoverageIndex coverage;
  SizeLimits limits;
  SnapContext snap;
  std::vector<PlacedBox> placed;
};

std::vector<Mesh> shapes_with_merges() {
  return {apply_rotation(shapes::torus({1.0, 0.216, 62, 7}), parse_rotation("61,84,241")),
          shapes::blob({.resolution = 16, .seed = 7}), shapes::mushroom({.dome_height = 0.3})};
}

// The merges check again only the boxes a merge can have made invalid (those overlapping the
// two boxes merged); every box of the final order is checked here, on grown candidate sets.
TEST(Merge, EveryBoxOfTheImprovedOrderHoldsOnlyObstaclesEarlierBoxesCutAway) {
  int merges = 0;
  for (const Mesh& shape : shapes_with_merges()) {
    const GrownSet set(shape);
    const ResolveResult r = set.resolve();
    merges += r.stats.merged;
    expect_valid_order(r.order, set.material);
    for (int p = 0; p < static_cast<int>(r.order.size()); ++p) {
      const auto excused = [&](const Corners& o) { return cut_away_before(o, r.order, p); };
      EXPECT_FALSE(set.candidates.obstacles[static_cast<int>(r.order[p].direction)].meets_open_box(
          r.order[p].box, excused))
          << "box " << p << " of " << r.order.size();
    }
  }
  EXPECT_GT(merges, 0);
}

// The merge search keeps each pair's try until a merge changes a box near it: when it stops,
// a search that tries every pair afresh must find no merge either (a try kept too long would
// hide one).
TEST(Merge, ASearchFromScratchFindsNoMergeTheKeptTriesMissed) {
  int merges = 0;
  for (const Mesh& shape : shapes_with_merges()) {
    const GrownSet set(shape);
    ResolveOptions merge_only;
    merge_only.reorder = false;
    const ResolveResult r = set.resolve(merge_only);
    merges += r.stats.merged;
    ConflictCache conflicts(set.material);
    const ResolveOptions filled = merge_only.with_grid_defaults(set.grid.spacing());
    const ImproveContext context{
        conflicts, set.volume, {filled.tiny_volume, filled.narrow_width}, &set.snap};
    std::vector<ResolvedBox> again = r.order;
    EXPECT_EQ(improve_order(again, context, {false, true}).merged, 0);
    EXPECT_EQ(again.size(), r.order.size());
  }
  EXPECT_GT(merges, 0);
}

}  // namespace
}  // namespace hfb
