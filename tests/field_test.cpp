#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>
#include <gtest/gtest.h>

#include "hfb/core/error.hpp"
#include "hfb/field/barrier.hpp"
#include "hfb/field/depth.hpp"
#include "hfb/field/direction_field.hpp"
#include "hfb/field/field_set.hpp"
#include "hfb/field/grid.hpp"

#include "support/meshes.hpp"

namespace hfb {
namespace {

using test::box_mesh;

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

// A sphere of radius 1 around `centre`: an icosahedron subdivided twice (320 faces).
Mesh icosphere(const Vec3& centre) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  for (const Vec3& v : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                        Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                        Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)}) {
    m.vertices.push_back(v.normalized());
  }
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int round = 0; round < 2; ++round) {
    std::map<std::pair<int, int>, int> middle;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = middle.try_emplace(key, static_cast<int>(m.vertices.size()));
      if (inserted) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<Triangle> faces;
    for (const Triangle& t : m.faces) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      faces.insert(faces.end(), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    m.faces = std::move(faces);
  }
  for (Vec3& v : m.vertices) v += centre;
  return m;
}

// Generalised winding number (sum of solid angles): an independent inside test.
double winding_number(const Mesh& mesh, const Vec3& p) {
  double total = 0.0;
  for (const Triangle& t : mesh.faces) {
    const Vec3 a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p,
               c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

double distance_to_surface(const Mesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  const auto point = [](const Vec3& v) { return Epick::Point_3(v.x(), v.y(), v.z()); };
  for (const Triangle& t : mesh.faces) {
    const Epick::Triangle_3 triangle(point(mesh.vertices[t[0]]), point(mesh.vertices[t[1]]),
                                     point(mesh.vertices[t[2]]));
    best = std::min(best, CGAL::squared_distance(point(p), triangle));
  }
  return std::sqrt(best);
}

std::vector<NodeLabel> random_labels(const Grid& grid, std::mt19937_64& rng) {
  std::vector<NodeLabel> labels(grid.node_count());
  for (NodeLabel& label : labels) {
    const auto r = rng() % 10;
    label = r < 4 ? NodeLabel::allowed : r < 8 ? NodeLabel::empty : NodeLabel::forbidden;
  }
  return labels;
}

// 1D cubic Hermite basis: the building block of Lekien and Marsden's tricubic interpolant.
std::array<double, 4> hermite(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return {2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2};
}

// Lekien-Marsden tricubic interpolation of one cell from node values and central-difference
// derivatives (f, fx, fy, fz, fxy, fxz, fyz, fxyz at the 8 corners), written independently of
// the Catmull-Rom form the library uses.
double lekien_marsden(const DirectionField& field, const Vec3& g) {
  std::array<int, 3> cell{};
  std::array<std::array<double, 4>, 3> basis{};
  for (int axis = 0; axis < 3; ++axis) {
    cell[axis] = static_cast<int>(std::floor(g[axis]));
    basis[axis] = hermite(g[axis] - cell[axis]);
  }
  const auto v = [&](int i, int j, int k) { return field.node_value(i, j, k); };
  // Derivative of order (dx, dy, dz) in {0, 1} at node (i, j, k), by central differences.
  const auto derivative = [&](int i, int j, int k, int dx, int dy, int dz) {
    double sum = 0.0;
    for (int a = -dx; a <= dx; a += 2) {
      for (int b = -dy; b <= dy; b += 2) {
        for (int c = -dz; c <= dz; c += 2) {
          const double sign = (dx ? a : 1) * (dy ? b : 1) * (dz ? c : 1);
          sum += sign * v(i + a, j + b, k + c);
        }
      }
    }
    return sum / static_cast<double>(1 << (dx + dy + dz));
  };
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int ci = corner & 1, cj = (corner >> 1) & 1, ck = (corner >> 2) & 1;
    for (int order = 0; order < 8; ++order) {
      const int dx = order & 1, dy = (order >> 1) & 1, dz = (order >> 2) & 1;
      // Hermite basis index: value (0) or slope (1) at the low (0, 1) or high (2, 3) end.
      const double weight = basis[0][2 * ci + dx] * basis[1][2 * cj + dy] * basis[2][2 * ck + dz];
      value += weight * derivative(cell[0] + ci, cell[1] + cj, cell[2] + ck, dx, dy, dz);
    }
  }
  return value;
}

// Gauss-Legendre quadrature of the interpolant over a box (grid coordinates), split at the
// cell planes: 2 points per piece and axis integrate the cubic pieces exactly.
double quadrature(const DirectionField& field, const Vec3& lo, const Vec3& hi, bool absolute) {
  const std::array<double, 2> nodes = {-1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)};
  std::array<std::vector<std::pair<double, double>>, 3> points;  // (position, weight) per axis
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> cuts = {lo[axis]};
    for (int c = static_cast<int>(std::floor(lo[axis])) + 1; c < hi[axis]; ++c) cuts.push_back(c);
    cuts.push_back(hi[axis]);
    for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
      const double mid = 0.5 * (cuts[p] + cuts[p + 1]), half = 0.5 * (cuts[p + 1] - cuts[p]);
      for (double node : nodes) points[axis].push_back({mid + half * node, half});
    }
  }
  double total = 0.0;
  for (const auto& [z, wz] : points[2]) {
    for (const auto& [y, wy] : points[1]) {
      for (const auto& [x, wx] : points[0]) {
        const double f = field.value_at(Vec3(x, y, z));
        total += wx * wy * wz * (absolute ? std::abs(f) : f);
      }
    }
  }
  return total;
}

TEST(DirectionField, InterpolantReproducesNodeValues) {
  std::mt19937_64 rng(1);
  const Grid grid(Vec3(0.5, -1.0, 2.0), 0.25, 7);
  const DirectionField field(grid, random_labels(grid, rng), 80);
  for (int k = 0; k < grid.nodes(); ++k) {
    for (int j = 0; j < grid.nodes(); ++j) {
      for (int i = 0; i < grid.nodes(); ++i) {
        const double expected = field.node_value(i, j, k);
        ASSERT_TRUE(expected == -1.0 || expected == 0.0 || expected == 80.0);
        ASSERT_NEAR(field.value_at(Vec3(i, j, k)), expected, 1e-12) << i << " " << j << " " << k;
      }
    }
  }
}

TEST(DirectionField, InterpolantIsLekienMarsdenWithCentralDifferences) {
  std::mt19937_64 rng(2);
  const Grid grid(Vec3::Zero(), 1.0, 8);
  const DirectionField field(grid, random_labels(grid, rng), 80);
  std::uniform_real_distribution<double> coordinate(1.0, 7.0);
  for (int sample = 0; sample < 500; ++sample) {
    const Vec3 g(coordinate(rng), coordinate(rng), coordinate(rng));
    ASSERT_NEAR(field.value_at(g), lekien_marsden(field, g), 1e-10) << g.transpose();
  }
}

TEST(DirectionField, BoxIntegralMatchesQuadrature) {
  std::mt19937_64 rng(3);
  const Grid grid(Vec3::Zero(), 1.0, 24);
  const DirectionField field(grid, random_labels(grid, rng), 80);
  // Boxes anywhere, partly outside the grid, thin, or inside a single cell.
  std::uniform_real_distribution<double> corner(-3.0, 28.0), size(0.0, 6.0), thin(0.01, 0.3);
  int tested = 0;
  for (int sample = 0; sample < 300; ++sample) {
    Vec3 lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = corner(rng);
      hi[axis] = lo[axis] + (sample % 5 == 0 ? thin(rng) : size(rng));
    }
    const double expected = quadrature(field, lo, hi, false);
    // Relative to the integral of |f| (0 outside the grid, where E must be exactly 0).
    const double scale = quadrature(field, lo, hi, true);
    tested += scale > 0.0;
    ASSERT_LE(std::abs(field.energy(lo, hi) - expected), 1e-9 * scale)
        << lo.transpose() << " / " << hi.transpose() << ": " << field.energy(lo, hi) << " vs "
        << expected;
  }
  EXPECT_GT(tested, 200);
}

TEST(DirectionField, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(4);
  const Grid grid(Vec3::Zero(), 1.0, 20);
  const DirectionField field(grid, random_labels(grid, rng), 80);
  std::uniform_real_distribution<double> corner(1.0, 12.0), size(0.2, 7.0);
  for (int sample = 0; sample < 200; ++sample) {
    Vec3 lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = corner(rng);
      hi[axis] = lo[axis] + size(rng);
    }
    DirectionField::Gradient gradient;
    const double energy = field.energy(lo, hi, gradient);
    EXPECT_DOUBLE_EQ(energy, field.energy(lo, hi));
    for (int c = 0; c < 6; ++c) {
      const double step = 1e-5;
      Vec3 lo_plus = lo, hi_plus = hi, lo_minus = lo, hi_minus = hi;
      (c < 3 ? lo_plus : hi_plus)[c % 3] += step;
      (c < 3 ? lo_minus : hi_minus)[c % 3] -= step;
      const double numeric =
          (field.energy(lo_plus, hi_plus) - field.energy(lo_minus, hi_minus)) / (2.0 * step);
      ASSERT_NEAR(gradient[c], numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
          << "coordinate " << c << " of " << lo.transpose() << " / " << hi.transpose();
    }
  }
}

TEST(DirectionField, EnergyKeepsItsPrecisionOnALargeGrid) {
  // Every node forbidden: the prefix sums grow to 80 * 161^3 = 3e8, yet the energy of a thin
  // box far from the origin keeps its full relative precision (the node sums are exact).
  const Grid grid(Vec3::Zero(), 1.0, 160);
  const DirectionField field(grid, std::vector<NodeLabel>(grid.node_count(), NodeLabel::forbidden),
                             80);
  const Vec3 lo(150.3, 151.1, 149.7), hi(150.3 + 1e-3, 152.0, 151.0);
  EXPECT_NEAR(field.energy(lo, hi), 80.0 * 1e-3 * 0.9 * 1.3, 1e-10);
}

TEST(Barriers, SeedBarrierIsInfiniteAtTheSeedAndVanishesAtT) {
  const double t = 0.1;
  EXPECT_TRUE(std::isinf(seed_barrier(0.0, t).value));
  EXPECT_TRUE(std::isinf(seed_barrier(-0.5, t).value));
  EXPECT_GT(seed_barrier(1e-9, t).value, 1e7);
  EXPECT_EQ(seed_barrier(t, t).value, 0.0);
  EXPECT_EQ(seed_barrier(2.0, t).value, 0.0);
  // Continuous with zero slope at t, decreasing inside, derivative as finite differences.
  EXPECT_NEAR(seed_barrier(t * (1 - 1e-6), t).value, 0.0, 1e-12);
  EXPECT_NEAR(seed_barrier(t * (1 - 1e-6), t).derivative, 0.0, 1e-8);
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 1; step < 50; ++step) {
    const double x = 0.002 * step;
    const BarrierValue b = seed_barrier(x, t);
    EXPECT_LT(b.value, previous);
    previous = b.value;
    const double numeric =
        (seed_barrier(x + 1e-7, t).value - seed_barrier(x - 1e-7, t).value) / 2e-7;
    EXPECT_NEAR(b.derivative, numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << x;
  }
}

TEST(Barriers, LogBarrierIsInfiniteAtTheLimitAndVanishesAtT) {
  const double t = 0.1;
  EXPECT_TRUE(std::isinf(log_barrier(0.0, t).value));
  EXPECT_TRUE(std::isinf(log_barrier(-1.0, t).value));
  EXPECT_GT(log_barrier(1e-12, t).value, 20.0);
  EXPECT_EQ(log_barrier(t, t).value, 0.0);
  EXPECT_NEAR(log_barrier(t * (1 - 1e-6), t).value, 0.0, 1e-11);
  EXPECT_NEAR(log_barrier(t * (1 - 1e-6), t).derivative, 0.0, 1e-4);
  for (int step = 1; step < 50; ++step) {
    const double x = 0.002 * step;
    const BarrierValue b = log_barrier(x, t);
    EXPECT_GT(b.value, 0.0);
    EXPECT_LT(b.derivative, 0.0);
    const double numeric = (log_barrier(x + 1e-8, t).value - log_barrier(x - 1e-8, t).value) / 2e-8;
    EXPECT_NEAR(b.derivative, numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << x;
  }
}

// The cube [0, 2]^3 on a grid of 0.5 cells with its planes inside cell layers 2 and 6: for +z
// the bottom (layer 2) is forbidden, the sides and the top are allowed.
TEST(DirectionField, NodeValuesOfACubeForPlusZ) {
  const Mesh cube = box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2));
  const Grid grid(Vec3::Constant(-1.25), 0.5, 9);
  const auto fields = build_direction_fields(cube, grid, 0.0, 80, {});
  const DirectionField& field = fields[static_cast<int>(Direction::pos_z)];
  const auto on_surface = [](int a, int b, int c) {
    const auto in = [](int x) { return x >= 2 && x <= 6; };
    const auto face = [](int x) { return x == 2 || x == 6; };
    return in(a) && in(b) && in(c) && (face(a) || face(b) || face(c));
  };
  const auto forbidden_cell = [&](int a, int b, int c) { return on_surface(a, b, c) && c == 2; };
  const auto allowed_cell = [&](int a, int b, int c) { return on_surface(a, b, c) && c != 2; };
  int counts[3] = {0, 0, 0};
  for (int k = 0; k < grid.nodes(); ++k) {
    for (int j = 0; j < grid.nodes(); ++j) {
      for (int i = 0; i < grid.nodes(); ++i) {
        bool allowed = false, forbidden = false;
        for (int c = k - 1; c <= k; ++c) {
          for (int b = j - 1; b <= j; ++b) {
            for (int a = i - 1; a <= i; ++a) {
              allowed = allowed || allowed_cell(a, b, c);
              forbidden = forbidden || forbidden_cell(a, b, c);
            }
          }
        }
        const double expected = allowed ? -1.0 : forbidden ? 80.0 : 0.0;
        ASSERT_EQ(field.node_value(i, j, k), expected) << i << " " << j << " " << k;
        ++counts[allowed ? 0 : forbidden ? 1 : 2];
      }
    }
  }
  // Under the bottom: the whole node layer z = -0.25 and the interior of z = 0.25 are
  // forbidden; a node of z = 0.25 on the rim touches a wall cell and takes the lower -1.
  EXPECT_EQ(field.node_value(4, 4, 2), 80.0);
  EXPECT_EQ(field.node_value(4, 4, 3), 80.0);
  EXPECT_EQ(field.node_value(2, 4, 3), -1.0);
  EXPECT_EQ(counts[1], 36 + 4);
  // -z sees the cube the other way up; the inside stays empty.
  const DirectionField& down = fields[static_cast<int>(Direction::neg_z)];
  EXPECT_EQ(down.node_value(4, 4, 7), 80.0);
  EXPECT_EQ(down.node_value(4, 4, 3), -1.0);
  EXPECT_EQ(down.node_value(4, 4, 5), 0.0);
}

TEST(Depth, InsideFlagsMatchWindingNumbersEvenThroughVertices) {
  // The box's corners and edges lie on grid lines: scanlines run through vertices and along
  // edges, which the symbolic perturbation must count once.
  const Mesh box = box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1.5));
  const Mesh sphere = icosphere(Vec3(0.1, 0.2, 0.3));
  const std::vector<std::pair<const Mesh*, Grid>> cases = {
      {&box, Grid(Vec3::Constant(-1.0), 0.25, 14)},
      {&box, Grid(Vec3(-0.93, -0.71, -0.52), 0.17, 22)},
      {&sphere, Grid(Vec3(-1.1, -1.0, -0.9), 0.125, 18)}};
  for (const auto& [mesh, grid] : cases) {
    for (Lattice lattice : {Lattice::nodes, Lattice::cell_centres}) {
      const std::vector<char> inside = inside_flags(*mesh, grid, lattice);
      const int count = lattice == Lattice::nodes ? grid.nodes() : grid.cells();
      const double offset = lattice == Lattice::nodes ? 0.0 : 0.5;
      int checked = 0, inside_count = 0;
      for (int k = 0; k < count; ++k) {
        for (int j = 0; j < count; ++j) {
          for (int i = 0; i < count; ++i) {
            const Vec3 p = grid.to_model(Vec3(i + offset, j + offset, k + offset));
            if (distance_to_surface(*mesh, p) < 1e-9) continue;  // on the surface: either way
            const bool expected = winding_number(*mesh, p) > 0.5;
            ASSERT_EQ(inside[(static_cast<std::size_t>(k) * count + j) * count + i], expected)
                << p.transpose();
            ++checked;
            inside_count += expected;
          }
        }
      }
      EXPECT_GT(inside_count, 20);
      EXPECT_GT(checked - inside_count, 20);
    }
  }
}

TEST(Depth, DeepNodesMatchBruteForceDistances) {
  const Mesh box = box_mesh(Vec3(0, 0, 0), Vec3(2, 1.2, 1.6));
  const Mesh sphere = icosphere(Vec3(0.1, 0.2, 0.3));
  const std::vector<std::tuple<const Mesh*, Grid, double>> cases = {
      {&box, Grid(Vec3(-0.37, -0.41, -0.29), 0.1, 28), 0.335},
      {&sphere, Grid(Vec3(-1.1, -1.0, -0.9), 0.1, 24), 0.4},
      {&sphere, Grid(Vec3(-1.1, -1.0, -0.9), 0.1, 24), 0.12}};
  for (const auto& [mesh, grid, height] : cases) {
    const DeepNodes depth = find_deep_nodes(*mesh, grid, height);
    int expected_count = 0;
    for (int k = 0; k < grid.nodes(); ++k) {
      for (int j = 0; j < grid.nodes(); ++j) {
        for (int i = 0; i < grid.nodes(); ++i) {
          const Vec3 p = grid.node_position(i, j, k);
          const double d = distance_to_surface(*mesh, p);
          if (std::abs(d - height) < 1e-9 || d < 1e-9) continue;
          const bool expected = winding_number(*mesh, p) > 0.5 && d > height;
          ASSERT_EQ(depth.deep[grid.node_index(i, j, k)] != 0, expected) << p.transpose();
          expected_count += expected;
        }
      }
    }
    EXPECT_EQ(depth.count, expected_count);
    EXPECT_GT(depth.count, 10);
    // The octree settles most nodes without a distance query of their own.
    EXPECT_LT(depth.distance_queries, static_cast<int>(grid.node_count()) / 3);
    // The obstacle points are deep nodes; with H >= sqrt(3) h only the boundary ones.
    for (const Vec3& p : depth.points) {
      const Vec3 g = grid.to_grid(p);
      const int i = static_cast<int>(std::lround(g.x())), j = static_cast<int>(std::lround(g.y())),
                k = static_cast<int>(std::lround(g.z()));
      ASSERT_EQ(grid.node_position(i, j, k), p);
      EXPECT_TRUE(depth.deep[grid.node_index(i, j, k)]);
    }
    if (height >= std::sqrt(3.0) * grid.spacing()) {
      EXPECT_LT(static_cast<int>(depth.points.size()), depth.count);
    } else {
      EXPECT_EQ(static_cast<int>(depth.points.size()), depth.count);
    }
  }
}

double interval_overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

TEST(Depth, MaterialVolumeIsExactToTheCellsTheSurfaceCrosses) {
  const Box solid{Vec3(0.3, 0.2, 0.1), Vec3(2.1, 1.7, 1.3)};
  const Mesh mesh = box_mesh(solid.lo, solid.hi);
  const Grid grid(Vec3(-0.5, -0.45, -0.55), 0.15, 22);
  const MaterialGrid material(mesh, grid);
  const auto point = [](const Vec3& v) { return Epick::Point_3(v.x(), v.y(), v.z()); };
  // Cells the surface passes through, found independently with CGAL.
  std::vector<Box> crossed;
  for (int k = 0; k < grid.cells(); ++k) {
    for (int j = 0; j < grid.cells(); ++j) {
      for (int i = 0; i < grid.cells(); ++i) {
        const Box cell = grid.cell_box(i, j, k);
        const Epick::Iso_cuboid_3 cuboid(point(cell.lo), point(cell.hi));
        for (const Triangle& t : mesh.faces) {
          const Epick::Triangle_3 triangle(point(mesh.vertices[t[0]]), point(mesh.vertices[t[1]]),
                                           point(mesh.vertices[t[2]]));
          if (CGAL::do_intersect(triangle, cuboid)) {
            crossed.push_back(cell);
            break;
          }
        }
      }
    }
  }
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> coordinate(-0.6, 2.8);
  const double h = grid.spacing();
  int loose = 0;
  for (int sample = 0; sample < 300; ++sample) {
    Box box;
    box.extend(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
    box.extend(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
    double exact = 1.0;
    for (int axis = 0; axis < 3; ++axis) {
      exact *= interval_overlap(box.lo[axis], box.hi[axis], solid.lo[axis], solid.hi[axis]);
    }
    int boundary_cells = 0;
    for (const Box& cell : crossed) boundary_cells += cell.overlaps_interior(box);
    const double bound = boundary_cells * h * h * h + 1e-12;
    const double error = std::abs(material.volume(box) - exact);
    ASSERT_LE(error, bound) << box.lo.transpose() << " / " << box.hi.transpose();
    loose += error > 0.5 * bound;
  }
  EXPECT_LT(loose, 300);  // the bound is not trivially loose everywhere
  EXPECT_NEAR(material.volume(Box{grid.origin(), grid.node_position(22, 22, 22)}), solid.volume(),
              crossed.size() * h * h * h);
  EXPECT_TRUE(material.cell_inside(10, 10, 5));
  EXPECT_FALSE(material.cell_inside(1, 1, 1));
}

TEST(Grid, AMeshFinerThanTheCellLimitGetsTheFinestGridThatFits) {
  const Mesh sphere = icosphere(Vec3(0.1, 0.2, 0.3));
  GridOptions options;
  options.spacing_scale = 0.05;  // about 200 cells across
  options.max_cells = 100;
  const Grid grid = make_grid(sphere, options);
  EXPECT_EQ(grid.cells(), 100);
  EXPECT_GT(grid.spacing(), mean_edge_length(sphere) * options.spacing_scale);
  // The finest that fits: one ulp less needs a cell more.
  const double side = bounding_box(sphere).extent().maxCoeff();
  EXPECT_EQ(std::ceil(side / grid.spacing()), 100 - 2 * options.padding_cells);
  EXPECT_GT(std::ceil(side / std::nextafter(grid.spacing(), 0.0)), 100 - 2 * options.padding_cells);
  // A grid that fits is left as asked.
  options.spacing_scale = 1.0;
  EXPECT_EQ(make_grid(sphere, options).spacing(), mean_edge_length(sphere));
  options.spacing_scale = 0.05;
  options.coarsen_to_fit = false;
  EXPECT_THROW(make_grid(sphere, options), UsageError);
}

TEST(FieldSet, BuildsTheGridFromTheMeshAndChecksItsOptions) {
  const Mesh sphere = icosphere(Vec3(0.1, 0.2, 0.3));
  FieldOptions options;
  options.max_height = MaxHeight{0.15, MaxHeight::Unit::diagonal_fraction};
  const FieldSet fields = build_fields(sphere, options);
  EXPECT_NEAR(fields.grid.spacing(), mean_edge_length(sphere), 1e-12);
  // The cube holds the bounding box with 3 cells of padding each side.
  const Box bounds = bounding_box(sphere);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GE(bounds.lo[axis] - fields.grid.origin()[axis], 3 * fields.grid.spacing() - 1e-9);
    EXPECT_GE(fields.grid.coordinate(axis, fields.grid.cells()) - bounds.hi[axis],
              3 * fields.grid.spacing() - 1e-9);
  }
  EXPECT_NEAR(fields.stats.max_height, 0.15 * bounding_box_diagonal(sphere), 1e-12);
  EXPECT_GT(fields.stats.deep_nodes, 0);
  EXPECT_FALSE(fields.deep_points.empty());
  // Deep nodes are forbidden in every direction.
  const Vec3 centre = fields.grid.to_grid(Vec3(0.1, 0.2, 0.3));
  for (Direction d : all_directions) {
    EXPECT_EQ(fields[d].node_value(static_cast<int>(std::round(centre.x())),
                                   static_cast<int>(std::round(centre.y())),
                                   static_cast<int>(std::round(centre.z()))),
              80.0);
  }
  FieldOptions bad = options;
  bad.grid.spacing_scale = 0.01;  // far too many cells
  bad.grid.coarsen_to_fit = false;
  EXPECT_THROW(build_fields(sphere, bad), UsageError);
  bad = options;
  bad.forbidden_value = 0;
  EXPECT_THROW(build_fields(sphere, bad), UsageError);
}

}  // namespace
}  // namespace hfb
