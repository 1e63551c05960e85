// The procedural shapes: every one is a closed, consistently and outward oriented 2-manifold
// with the expected genus, without degenerate faces or self-intersections, with the analytic
// volume and area where there is one, and the same on every call.
#include "hfb/shapes/shapes.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <gtest/gtest.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/shapes/registry.hpp"

namespace hfb {
namespace {

using std::numbers::pi;

// Combinatorial facts about an indexed triangle mesh, computed without CGAL.
struct Topology {
  int unmatched_edges = 0;        // directed edges without exactly one opposite twin
  int non_manifold_vertices = 0;  // vertices whose faces do not form a single fan
  int components = 0;
  int euler_characteristic = 0;  // V - E + F over referenced vertices
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

Topology topology(const Mesh& mesh) {
  Topology t;
  std::map<std::pair<int, int>, int> directed;
  for (const Triangle& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) ++directed[{f[i], f[(i + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    const auto twin = directed.find({edge.second, edge.first});
    if (count != 1 || twin == directed.end() || twin->second != 1) ++t.unmatched_edges;
  }
  // Around each vertex v, face (v, b, c) links b to c; a single fan is a single cycle.
  std::vector<std::map<int, int>> link(mesh.vertices.size());
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Triangle& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) {
      link[f[i]][f[(i + 1) % 3]] = f[(i + 2) % 3];
      parent[find_root(parent, f[i])] = find_root(parent, f[(i + 1) % 3]);
    }
  }
  int vertices = 0;
  for (std::size_t v = 0; v < link.size(); ++v) {
    if (link[v].empty()) continue;
    ++vertices;
    if (find_root(parent, static_cast<int>(v)) == static_cast<int>(v)) ++t.components;
    const int start = link[v].begin()->first;
    std::size_t length = 0;
    int b = start;
    do {
      const auto next = link[v].find(b);
      if (next == link[v].end()) break;
      b = next->second;
      ++length;
    } while (b != start && length <= link[v].size());
    if (b != start || length != link[v].size()) ++t.non_manifold_vertices;
  }
  t.euler_characteristic =
      vertices - static_cast<int>(directed.size() / 2) + static_cast<int>(mesh.faces.size());
  return t;
}

double smallest_angle_degrees(const Mesh& mesh) {
  double smallest = 180.0;
  for (const Triangle& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = mesh.vertices[f[(i + 1) % 3]] - mesh.vertices[f[i]];
      const Vec3 b = mesh.vertices[f[(i + 2) % 3]] - mesh.vertices[f[i]];
      smallest = std::min(smallest, std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / pi);
    }
  }
  return smallest;
}

struct ShapeCase {
  std::string name;
  std::function<Mesh()> make;  // at a small resolution, for speed
  int genus;
  std::optional<double> volume;  // analytic, model units^3
  std::optional<double> area;    // analytic, model units^2
  double relative_tolerance;     // for volume and area: discretisation error allowed
  double min_angle_degrees;      // triangle quality this shape guarantees
  int components = 1;            // of genus `genus` in all
};

std::ostream& operator<<(std::ostream& out, const ShapeCase& c) {
  return out << c.name;
}

double spiky_volume(const shapes::SpikyCubeOptions& o) {
  const double base = o.spike_base * o.size / o.spikes;
  return std::pow(o.size, 3) + 6.0 * o.spikes * o.spikes * base * base * o.spike_height / 3.0;
}

double spiky_area(const shapes::SpikyCubeOptions& o) {
  const double base = o.spike_base * o.size / o.spikes;
  const double slant = std::hypot(o.spike_height, 0.5 * base);
  const double per_face =
      o.size * o.size + o.spikes * o.spikes * (2.0 * base * slant - base * base);
  return 6.0 * per_face;
}

std::vector<ShapeCase> shape_cases() {
  const shapes::BoxOptions box{2.0, 3.0, 1.5, 4};
  const shapes::SpikyCubeOptions spiky{2.0, 2, 0.8, 0.5, 10};
  return {
      {"box", [=] { return shapes::box(box); }, 0, 9.0, 27.0, 1e-12, 40.0},
      {"l_shape", [] { return shapes::l_shape({.resolution = 8}); }, 0, 1.75, 11.5, 1e-12, 44.9},
      {"stairs", [] { return shapes::stairs({.resolution = 8}); }, 0, 2.5, 13.0, 1e-12, 44.9},
      {"mushroom", [] { return shapes::mushroom({.dome_height = 0.0, .resolution = 8}); }, 0, 1.64,
       10.72, 1e-12, 25.0},
      {"domed_mushroom", [] { return shapes::mushroom({.resolution = 8}); }, 0,
       1.64 + 4.0 / 9.0 * 1.6 * 1.6 * 0.3, std::nullopt, 0.01, 20.0},
      {"holed_slab", [] { return shapes::holed_slab({.resolution = 16}); }, 3, 2.625, 19.0, 1e-12,
       35.0},
      {"hollow_box", [] { return shapes::hollow_box({.resolution = 6}); }, 0, 8.0 - 1.0,
       6.0 * 4.0 + 6.0 * 1.0, 1e-12, 35.0, 2},
      {"spiky_cube", [=] { return shapes::spiky_cube(spiky); }, 0, spiky_volume(spiky),
       spiky_area(spiky), 1e-12, 30.0},
      // An inscribed polyhedron: smaller than the sphere by O(edge^2).
      {"sphere", [] { return shapes::sphere({.radius = 1.5, .subdivisions = 2}); }, 0,
       4.0 / 3.0 * pi * std::pow(1.5, 3), 4.0 * pi * 1.5 * 1.5, 0.04, 40.0},
      {"hollow_sphere", [] { return shapes::hollow_sphere(); }, 0,
       4.0 / 3.0 * pi * (1.0 - std::pow(0.6, 3)), 4.0 * pi * (1.0 + 0.6 * 0.6), 0.04, 40.0, 2},
      // 24 segments around the tube lose about (2 pi / 24)^2 / 6 of the volume.
      {"torus",
       [] {
         return shapes::torus({1.0, 0.3, 48, 24});
       },
       1, 2.0 * pi * pi * 1.0 * 0.09, 4.0 * pi * pi * 0.3, 0.015, 20.0},
      {"blob", [] { return shapes::blob({.resolution = 10}); }, 0, std::nullopt, std::nullopt, 0.0,
       15.0},
  };
}

// The checker itself must see the defects it is there to catch.
TEST(TopologyCheck, SeesFlippedMissingAndPinchedFaces) {
  const Mesh cube = shapes::box({.resolution = 1});
  EXPECT_EQ(topology(cube).unmatched_edges, 0);
  EXPECT_EQ(topology(cube).euler_characteristic, 2);

  Mesh flipped = cube;
  std::swap(flipped.faces[3][0], flipped.faces[3][1]);
  EXPECT_GT(topology(flipped).unmatched_edges, 0);

  Mesh open = cube;
  open.faces.pop_back();
  EXPECT_GT(topology(open).unmatched_edges, 0);

  // Two tetrahedra sharing one vertex: every edge is fine, the shared vertex is not.
  Mesh pinched;
  pinched.vertices = {{0, 0, 0},  {1, 0, 0},  {0, 1, 0}, {0, 0, 1},
                      {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  pinched.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                   {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  EXPECT_EQ(topology(pinched).unmatched_edges, 0);
  EXPECT_EQ(topology(pinched).non_manifold_vertices, 1);
}

class EveryShape : public testing::TestWithParam<ShapeCase> {};

TEST_P(EveryShape, IsAClosedOrientedManifoldOfTheRightGenus) {
  const Mesh mesh = GetParam().make();
  ASSERT_FALSE(mesh.empty());
  const Topology t = topology(mesh);
  EXPECT_EQ(t.unmatched_edges, 0) << "open, non-manifold or inconsistently oriented edges";
  EXPECT_EQ(t.non_manifold_vertices, 0);
  EXPECT_EQ(t.components, GetParam().components);
  EXPECT_EQ(t.euler_characteristic, 2 * GetParam().components - 2 * GetParam().genus);
  EXPECT_GT(signed_volume(mesh), 0.0) << "inward oriented";
}

TEST_P(EveryShape, HasNoDegenerateOrSkinnyFacesAndNoUnusedVertices) {
  const Mesh mesh = GetParam().make();
  const double diagonal = bounding_box_diagonal(mesh);
  std::vector<bool> used(mesh.vertices.size(), false);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) << "face " << f;
    EXPECT_GT(face_area(mesh, f), 1e-9 * diagonal * diagonal) << "face " << f;
    for (int v : t) used[v] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  EXPECT_GE(smallest_angle_degrees(mesh), GetParam().min_angle_degrees);
}

TEST_P(EveryShape, DoesNotSelfIntersect) {
  int skipped = 0;
  const auto mesh = cgal::to_surface_mesh<cgal::InexactMesh>(GetParam().make(), &skipped);
  ASSERT_EQ(skipped, 0);
  EXPECT_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(mesh));
}

TEST_P(EveryShape, IsTheSameOnEveryCall) {
  const Mesh first = GetParam().make();
  const Mesh second = GetParam().make();
  EXPECT_EQ(first.vertices, second.vertices);
  EXPECT_EQ(first.faces, second.faces);
}

INSTANTIATE_TEST_SUITE_P(Shapes, EveryShape, testing::ValuesIn(shape_cases()),
                         [](const auto& info) { return info.param.name; });

class AnalyticShape : public testing::TestWithParam<ShapeCase> {};

TEST_P(AnalyticShape, HasTheAnalyticVolumeAndArea) {
  const ShapeCase& c = GetParam();
  const Mesh mesh = c.make();
  EXPECT_NEAR(signed_volume(mesh), *c.volume, c.relative_tolerance * *c.volume);
  if (c.area) {
    EXPECT_NEAR(surface_area(mesh), *c.area, c.relative_tolerance * *c.area);
  }
}

std::vector<ShapeCase> analytic_cases() {
  std::vector<ShapeCase> cases = shape_cases();
  std::erase_if(cases, [](const ShapeCase& c) { return !c.volume; });
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Shapes, AnalyticShape, testing::ValuesIn(analytic_cases()),
                         [](const auto& info) { return info.param.name; });

TEST(Shapes, ResolutionControlsTheFaceCount) {
  EXPECT_EQ(shapes::box({.resolution = 1}).faces.size(), 12u);
  EXPECT_EQ(shapes::box({.resolution = 5}).faces.size(), 6u * 25 * 2);
  EXPECT_EQ(shapes::sphere({.subdivisions = 0}).faces.size(), 20u);
  EXPECT_EQ(shapes::sphere({.subdivisions = 3}).faces.size(), 1280u);
  EXPECT_EQ(shapes::torus({.major_segments = 10, .minor_segments = 5}).faces.size(), 100u);
  EXPECT_LT(shapes::blob({.resolution = 8}).faces.size(),
            shapes::blob({.resolution = 16}).faces.size());
}

// Curved shapes converge to their analytic volume at second order: doubling the resolution
// divides the error by about four.
TEST(Shapes, CurvedShapesConvergeToTheAnalyticVolume) {
  const double sphere_volume = 4.0 / 3.0 * pi;
  const double coarse_sphere = sphere_volume - signed_volume(shapes::sphere({.subdivisions = 2}));
  const double fine_sphere = sphere_volume - signed_volume(shapes::sphere({.subdivisions = 3}));
  EXPECT_GT(fine_sphere, 0.0);  // inscribed
  EXPECT_GT(coarse_sphere / fine_sphere, 3.5);

  const double torus_volume = 2.0 * pi * pi * 1.0 * 0.35 * 0.35;
  const double coarse_torus =
      torus_volume - signed_volume(shapes::torus({.major_segments = 24, .minor_segments = 8}));
  const double fine_torus =
      torus_volume - signed_volume(shapes::torus({.major_segments = 48, .minor_segments = 16}));
  EXPECT_GT(fine_torus, 0.0);
  EXPECT_GT(coarse_torus / fine_torus, 3.5);
}

TEST(Shapes, HoledSlabGenusFollowsTheHoleCount) {
  for (int holes : {1, 5}) {
    const Mesh mesh = shapes::holed_slab({.width = 6.0, .holes = holes, .resolution = 12});
    EXPECT_EQ(topology(mesh).euler_characteristic, 2 - 2 * holes) << holes << " holes";
  }
}

TEST(Shapes, MushroomCapOverhangsTheStem) {
  const shapes::MushroomOptions o;
  const Mesh mesh = shapes::mushroom(o);
  // Downward faces at the cap's underside cover the annulus around the stem.
  double downward_area = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Vec3 centre = (mesh.vertices[mesh.faces[f][0]] + mesh.vertices[mesh.faces[f][1]] +
                         mesh.vertices[mesh.faces[f][2]]) /
                        3.0;
    if (face_normal(mesh, f).z() < -0.99 && std::abs(centre.z() - o.stem_height) < 1e-12) {
      downward_area += face_area(mesh, f);
    }
  }
  EXPECT_NEAR(downward_area, o.cap_width * o.cap_width - o.stem_width * o.stem_width, 1e-12);
}

TEST(Shapes, BlobKeepsItsThinParts) {
  // The arm reaches past y = 1.3 and the ear past z = 1.25 (the body ends at 0.7 and the head
  // at 1.0): losing either would shrink the bounding box.
  for (double thickness : {0.08, 0.16}) {
    const Box box = bounding_box(shapes::blob({.thickness = thickness, .resolution = 12}));
    EXPECT_GT(box.hi.y(), 1.3) << "thickness " << thickness;
    EXPECT_GT(box.hi.z(), 1.25) << "thickness " << thickness;
  }
}

TEST(Shapes, BlobSeedChangesTheMeshButNotItsValidity) {
  const Mesh a = shapes::blob({.resolution = 10, .seed = 1});
  const Mesh b = shapes::blob({.resolution = 10, .seed = 2});
  EXPECT_NE(a.vertices, b.vertices);
  EXPECT_EQ(topology(b).unmatched_edges, 0);
  EXPECT_EQ(topology(b).euler_characteristic, 2);
  EXPECT_NEAR(signed_volume(a), signed_volume(b), 0.05 * signed_volume(a));
}

TEST(Shapes, OutOfRangeOptionsAreUsageErrors) {
  EXPECT_THROW(shapes::box({.size_x = 0.0}), UsageError);
  EXPECT_THROW(shapes::box({.resolution = 0}), UsageError);
  EXPECT_THROW(shapes::l_shape({.thickness = 2.0}), UsageError);
  EXPECT_THROW(shapes::mushroom({.stem_width = 2.0}), UsageError);
  EXPECT_THROW(shapes::holed_slab({.width = 1.0}), UsageError);
  EXPECT_THROW(shapes::spiky_cube({.spike_base = 1.0}), UsageError);
  EXPECT_THROW(shapes::sphere({.subdivisions = 10}), UsageError);
  EXPECT_THROW(shapes::torus({.minor_radius = 1.0}), UsageError);
  EXPECT_THROW(shapes::hollow_sphere({.cavity_radius = 1.0}), UsageError);
  // An icosahedron's faces come within 0.795 of its centre: a cavity of 0.8 would cross them.
  EXPECT_THROW(shapes::hollow_sphere({.cavity_radius = 0.8, .subdivisions = 0}), UsageError);
  EXPECT_NO_THROW(shapes::hollow_sphere({.cavity_radius = 0.79, .subdivisions = 0}));
  EXPECT_THROW(shapes::blob({.thickness = std::nan("")}), UsageError);
  try {
    shapes::l_shape({.thickness = 2.0});
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("l-shape: thickness = 2"), std::string::npos) << e.what();
  }
}

TEST(Registry, ListsEveryShapeWithItsDefaults) {
  std::vector<std::string> names;
  for (const shapes::ShapeInfo& info : shapes::list_shapes()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty());
    EXPECT_FALSE(info.parameters.empty()) << info.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"box", "l-shape", "stairs", "mushroom", "holed-slab",
                                             "hollow-box", "spiky-cube", "sphere", "hollow-sphere",
                                             "noisy-sphere", "torus", "blob"}));
  const auto torus = shapes::list_shapes()[10];
  ASSERT_EQ(torus.parameters.size(), 4u);
  EXPECT_EQ(torus.parameters[1].name, "minor_radius");
  EXPECT_EQ(torus.parameters[1].default_value, "0.35");
}

TEST(Registry, GeneratesWithDefaultsAndGivenParameters) {
  const Mesh by_name = shapes::generate_shape("stairs", {{"steps", "3"}, {"rise", "0.25"}});
  const Mesh direct = shapes::stairs({.steps = 3, .rise = 0.25});
  EXPECT_EQ(by_name.vertices, direct.vertices);
  EXPECT_EQ(by_name.faces, direct.faces);
  EXPECT_EQ(shapes::generate_shape("sphere", {}).faces, shapes::sphere().faces);
  EXPECT_EQ(shapes::generate_shape("blob", {{"resolution", "8"}, {"seed", "7"}}).vertices,
            shapes::blob({.resolution = 8, .seed = 7}).vertices);
}

std::string usage_error_message(const std::string& name,
                                const std::map<std::string, std::string>& params) {
  try {
    shapes::generate_shape(name, params);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no UsageError";
}

TEST(Registry, RejectsUnknownNamesParametersAndBadValues) {
  EXPECT_NE(usage_error_message("cube", {}).find("valid shapes: box, l-shape"), std::string::npos);
  EXPECT_NE(usage_error_message("box", {{"size", "1"}}).find("valid parameters: size_x, size_y"),
            std::string::npos);
  for (const char* bad : {"", "abc", "1.5x", "nan", "inf", "1e999"}) {
    EXPECT_NE(usage_error_message("box", {{"size_x", bad}}).find("is not a number"),
              std::string::npos)
        << "'" << bad << "'";
  }
  EXPECT_NE(usage_error_message("box", {{"resolution", "2.5"}}).find("is not an integer"),
            std::string::npos);
  EXPECT_NE(usage_error_message("blob", {{"seed", "-1"}}).find("is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(usage_error_message("sphere", {{"subdivisions", "12"}}).find("out of range"),
            std::string::npos);
}

}  // namespace
}  // namespace hfb
