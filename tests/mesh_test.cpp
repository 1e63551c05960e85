#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/holes.hpp"
#include "hfb/mesh/info.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/mesh/remesh.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/scan_repair.hpp"
#include "hfb/mesh/separate.hpp"
#include "hfb/mesh/triangulate.hpp"
#include "hfb/mesh/unite.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/decimated.hpp"
#include "support/meshes.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

// ---- small meshes built in code --------------------------------------------------------

Mesh tetrahedron() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

using test::box_mesh_other_diagonals;
using test::combined;
using test::cube;
using test::inverted;

/// A torus (genus 1) with `around` x `across` quads split into triangles.
Mesh torus(int around = 24, int across = 12) {
  Mesh m;
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < across; ++j) {
      const double u = 2 * std::numbers::pi * i / around;
      const double v = 2 * std::numbers::pi * j / across;
      m.vertices.emplace_back((3 + std::cos(v)) * std::cos(u), (3 + std::cos(v)) * std::sin(u),
                              std::sin(v));
    }
  }
  const auto id = [&](int i, int j) { return (i % around) * across + (j % across); };
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < across; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

fs::path write_text(const std::string& dir, const std::string& name, const std::string& content) {
  fs::path path = test::scratch_dir("mesh-" + dir) / name;
  test::write_file(path, content);
  return path;
}

template <class T>
void append_raw(std::string& out, T value, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

/// The InputError message of read_polygon_soup, or "" when it succeeds.
std::string read_error(const fs::path& path) {
  try {
    read_polygon_soup(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CanonicalOrder, TheOrderOfVerticesAndFacesNoLongerMatters) {
  const Mesh mesh = combined(cube(), cube(Vec3(2, 0, 0)));
  // The same mesh with its vertices renumbered, its faces shuffled and each started at
  // another corner.
  std::mt19937 rng(3);
  std::vector<int> renumbered(mesh.vertices.size());
  std::iota(renumbered.begin(), renumbered.end(), 0);
  std::shuffle(renumbered.begin(), renumbered.end(), rng);
  Mesh shuffled;
  shuffled.vertices.resize(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    shuffled.vertices[renumbered[v]] = mesh.vertices[v];
  }
  for (const Triangle& t : mesh.faces) {
    Triangle f = {renumbered[t[0]], renumbered[t[1]], renumbered[t[2]]};
    std::rotate(f.begin(), f.begin() + static_cast<int>(rng() % 3), f.end());
    shuffled.faces.push_back(f);
  }
  std::shuffle(shuffled.faces.begin(), shuffled.faces.end(), rng);
  ASSERT_NE(shuffled.faces, mesh.faces);

  const Mesh canonical = in_canonical_order(mesh);
  EXPECT_EQ(in_canonical_order(shuffled).vertices, canonical.vertices);
  EXPECT_EQ(in_canonical_order(shuffled).faces, canonical.faces);
  EXPECT_TRUE(std::is_sorted(canonical.faces.begin(), canonical.faces.end()));
  EXPECT_EQ(canonical.vertices.front(), Vec3(0, 0, 0));
  // Still the same solid: orientation kept.
  EXPECT_DOUBLE_EQ(signed_volume(canonical), 2.0);
  EXPECT_TRUE(check_solid(canonical).usable());
}

// ---- readers and writers ----------------------------------------------------------------

class WriteRead : public ::testing::TestWithParam<std::string> {};

TEST_P(WriteRead, RoundTripsExactly) {
  Mesh mesh = cube(Vec3(0.1, -1.0 / 3.0, 1e-7), 1.0 + 1e-12);
  const bool stl = GetParam() == ".stl";
  if (stl) mesh = cube(Vec3(0.5, -2, 4), 0.25);  // float-exact, as STL stores floats
  const fs::path path = test::scratch_dir("mesh-roundtrip" + GetParam()) / ("cube" + GetParam());
  write_mesh(mesh, path);
  const PolygonSoup soup = read_polygon_soup(path);
  Mesh back = triangulate_polygons(soup);
  if (stl) {
    EXPECT_EQ(back.vertices.size(), 36U);  // STL stores three corners per triangle
    EXPECT_EQ(merge_duplicate_vertices(back), 28);
  }
  ASSERT_EQ(back.faces.size(), mesh.faces.size());
  ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(back.vertices[back.faces[f][i]], mesh.vertices[mesh.faces[f][i]]);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, WriteRead,
                         ::testing::Values(".obj", ".off", ".ply", ".stl", ".OBJ"));

TEST(ReadObj, ReadsSlashesNegativeIndicesColoursAndPolygons) {
  const fs::path path =
      write_text("read-obj", "quad.obj",
                 "# comment\nmtllib x.mtl\nv 0 0 0 0.5 0.5 0.5\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                 "vn 0 0 1\nvt 0 0\no thing\ng part\ns off\nusemtl m\n"
                 "f 1/1/1 2/1/1 3//1 4\nf -4 -2 -1  # relative\nl 1 2\n");
  const PolygonSoup soup = read_polygon_soup(path);
  ASSERT_EQ(soup.points.size(), 4U);
  ASSERT_EQ(soup.polygons.size(), 2U);
  EXPECT_EQ(soup.polygons[0], (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(soup.polygons[1], (std::vector<int>{0, 2, 3}));
}

TEST(ReadOff, ReadsCommentsColoursAndCountsOnTheKeywordLine) {
  const fs::path path =
      write_text("read-off", "tet.off",
                 "COFF 4 4 6\n# a comment\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n\n"
                 "0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n3 0 2 1\n3 0 1 3 1 0 0\n3 0 3 2\n3 1 2 3\n");
  const PolygonSoup soup = read_polygon_soup(path);
  EXPECT_EQ(soup.points.size(), 4U);
  ASSERT_EQ(soup.polygons.size(), 4U);
  EXPECT_EQ(soup.polygons[1], (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(soup.points[3], Vec3(0, 0, 1));
}

TEST(ReadOff, ReadsBinaryOff) {
  const Mesh tet = tetrahedron();
  std::string bytes = "OFF BINARY\n";
  for (std::int32_t count : {4, 4, 0}) append_raw(bytes, count, true);
  for (const Vec3& p : tet.vertices) {
    for (int i = 0; i < 3; ++i) append_raw(bytes, static_cast<float>(p[i]), true);
  }
  for (const Triangle& t : tet.faces) {
    append_raw(bytes, std::int32_t{3}, true);
    for (int v : t) append_raw(bytes, std::int32_t{v}, true);
    append_raw(bytes, std::int32_t{0}, true);
  }
  const PolygonSoup soup = read_polygon_soup(write_text("read-off-binary", "tet.off", bytes));
  EXPECT_EQ(soup.points, tet.vertices);
  ASSERT_EQ(soup.polygons.size(), 4U);
  EXPECT_EQ(soup.polygons[3], (std::vector<int>{1, 2, 3}));
}

TEST(ReadStl, ReadsAsciiStl) {
  const fs::path path =
      write_text("read-stl", "tri.stl",
                 "solid my part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                 "   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid my part\n");
  const PolygonSoup soup = read_polygon_soup(path);
  ASSERT_EQ(soup.polygons.size(), 1U);
  EXPECT_EQ(soup.points[1], Vec3(1, 0, 0));
}

TEST(ReadStl, AsciiAndBinaryStlGiveTheSameSolid) {
  const Mesh mesh = cube(Vec3(-1, 2, 0.5), 0.75);
  std::ostringstream ascii;
  ascii.precision(9);
  ascii << "solid cube\n";
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Vec3 n = face_normal(mesh, f);
    ascii << "facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\nouter loop\n";
    for (int v : mesh.faces[f]) {
      ascii << "vertex " << mesh.vertices[v].x() << ' ' << mesh.vertices[v].y() << ' '
            << mesh.vertices[v].z() << '\n';
    }
    ascii << "endloop\nendfacet\n";
  }
  ascii << "endsolid cube\n";
  const fs::path dir = test::scratch_dir("mesh-stl-ascii-binary");
  test::write_file(dir / "ascii.stl", ascii.str());
  write_mesh(mesh, dir / "binary.stl");
  const LoadedMesh from_ascii = load_solid(dir / "ascii.stl");
  const LoadedMesh from_binary = load_solid(dir / "binary.stl");
  EXPECT_EQ(from_ascii.mesh.vertices, from_binary.mesh.vertices);
  EXPECT_EQ(from_ascii.mesh.faces, from_binary.mesh.faces);
  ASSERT_EQ(from_ascii.mesh.faces.size(), mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(from_ascii.mesh.vertices[from_ascii.mesh.faces[f][i]],
                mesh.vertices[mesh.faces[f][i]]);
    }
  }
}

TEST(ReadStl, BinaryStlWhoseHeaderStartsWithSolidIsBinary) {
  std::string bytes = "solid but binary";
  bytes.resize(80, ' ');
  append_raw(bytes, std::uint32_t{1});
  for (float value : {0.F, 0.F, 1.F, 0.F, 0.F, 0.F, 1.F, 0.F, 0.F, 0.F, 1.F, 0.F})
    append_raw(bytes, value);
  append_raw(bytes, std::uint16_t{0});
  const PolygonSoup soup = read_polygon_soup(write_text("read-stl-solid", "tri.stl", bytes));
  ASSERT_EQ(soup.polygons.size(), 1U);
  EXPECT_EQ(soup.points[2], Vec3(0, 1, 0));
}

TEST(ReadPly, ReadsAsciiPlyWithExtraElementsAndProperties) {
  const fs::path path = write_text(
      "read-ply", "tet.ply",
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "element face 4\nproperty list uchar int vertex_indices\nproperty int flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n3 0 2 1 7\n3 0 1 3 7\n3 0 3 2 7\n3 1 2 3 7\n0 1\n");
  const PolygonSoup soup = read_polygon_soup(path);
  EXPECT_EQ(soup.points, tetrahedron().vertices);
  ASSERT_EQ(soup.polygons.size(), 4U);
  EXPECT_EQ(soup.polygons[1], (std::vector<int>{0, 1, 3}));
}

TEST(ReadPly, ReadsBigEndianPly) {
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n";
  for (double value : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) append_raw(bytes, value, true);
  append_raw(bytes, std::uint8_t{3});
  for (std::uint32_t v : {0U, 1U, 2U}) append_raw(bytes, v, true);
  const PolygonSoup soup = read_polygon_soup(write_text("read-ply-be", "tri.ply", bytes));
  ASSERT_EQ(soup.polygons.size(), 1U);
  EXPECT_EQ(soup.points[1], Vec3(1, 0, 0));
  EXPECT_EQ(soup.polygons[0], (std::vector<int>{0, 1, 2}));
}

// ---- hostile and malformed files --------------------------------------------------------

struct BadFile {
  std::string name;
  std::string content;
  std::string expected;  ///< part of the message
};

std::string binary_stl_claiming(std::uint32_t triangles) {
  std::string bytes(80, 'x');
  append_raw(bytes, triangles);
  bytes += std::string(50, '\0');
  return bytes;
}

std::string stl_with_nan() {
  std::string bytes(80, 'x');
  append_raw(bytes, std::uint32_t{1});
  for (int i = 0; i < 12; ++i)
    append_raw(bytes, i == 4 ? std::numeric_limits<float>::quiet_NaN() : 0.F);
  append_raw(bytes, std::uint16_t{0});
  return bytes;
}

std::string junk(std::size_t size) {
  std::mt19937 random(7);
  std::string bytes;
  for (std::size_t i = 0; i < size; ++i) bytes += static_cast<char>(random() & 0xff);
  return bytes;
}

std::string binary_off_claiming(std::int32_t faces) {
  std::string bytes = "OFF BINARY\n";
  for (std::int32_t count : {3, faces, 0}) append_raw(bytes, count, true);
  for (int i = 0; i < 9; ++i) append_raw(bytes, 0.F, true);
  return bytes;
}

void PrintTo(const BadFile& bad, std::ostream* out) {
  *out << bad.name;
}

class Malformed : public ::testing::TestWithParam<BadFile> {};

TEST_P(Malformed, IsRejectedWithAMessageNamingTheFile) {
  const BadFile& bad = GetParam();
  const fs::path path = write_text("malformed-" + bad.name, bad.name, bad.content);
  const std::string message = read_error(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find(bad.expected), std::string::npos) << message;
}

const std::string ply_header =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\n";

INSTANTIATE_TEST_SUITE_P(
    Files, Malformed,
    ::testing::Values(
        BadFile{"empty.obj", "", "empty"}, BadFile{"empty.stl", "", "empty"},
        BadFile{"junk.stl", junk(4000), "declares"}, BadFile{"junk.ply", junk(4000), "line 'ply'"},
        BadFile{"junk.off", junk(4000), "OFF keyword"}, BadFile{"junk.obj", junk(4000), "no faces"},
        BadFile{"vertices.obj", "v 0 0 0\nv 1 0 0\n", "no faces"},
        BadFile{"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
        BadFile{"inf.obj", "v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
        BadFile{"nan.stl", stl_with_nan(), "non-finite"},
        BadFile{"short-vertex.obj", "v 0 0\n", "line 1"},
        BadFile{"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "do not exist"},
        BadFile{"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "do not exist"},
        BadFile{"two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "fewer than 3"},
        BadFile{"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "do not exist"},
        BadFile{"huge.stl", binary_stl_claiming(1U << 31), "declares 2147483648 triangles"},
        BadFile{"huge.off", "OFF\n3 2147483646 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                "face 1 of 2147483646"},
        BadFile{"huge-face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2147483647 0 1 2\n",
                "invalid face size"},
        BadFile{"huge-binary.off", binary_off_claiming(std::numeric_limits<std::int32_t>::max()),
                "declares"},
        BadFile{
            "huge.ply",
            ply_header +
                "element face 2147483648\nproperty list uchar int vertex_indices\nend_header\n" +
                std::string(40, '\0'),
            "declares 2147483648 face"},
        BadFile{"huge-list.ply",
                ply_header + "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
                    std::string(36, '\0') + std::string("\x00\x00\x00\x40", 4) +
                    std::string(12, '\0'),
                "file ends early"},
        BadFile{"bad.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
                "no x, y and z"},
        BadFile{"model.xyz", "v 0 0 0\n", "unknown mesh format"}));

TEST(ReadPolygonSoup, MissingFileFolderAndPipeAreInputErrors) {
  const fs::path dir = test::scratch_dir("mesh-missing");
  EXPECT_NE(read_error(dir / "none.obj").find("no such file"), std::string::npos);
  fs::create_directories(dir / "folder.obj");
  EXPECT_NE(read_error(dir / "folder.obj").find("folder"), std::string::npos);
  ASSERT_EQ(mkfifo((dir / "pipe.obj").c_str(), 0600), 0);  // reading it would block
  EXPECT_NE(read_error(dir / "pipe.obj").find("not a regular file"), std::string::npos);
}

TEST(WriteMesh, UnknownExtensionAndUnwritablePathFail) {
  const fs::path dir = test::scratch_dir("mesh-write-fail");
  EXPECT_THROW(write_mesh(cube(), dir / "cube.xyz"), UsageError);
  EXPECT_THROW(write_mesh(cube(), dir / "no-such-folder" / "cube.obj"), IoError);
}

// ---- triangulation ----------------------------------------------------------------------

/// An L-shaped prism whose end faces are non-convex hexagons starting at the reflex corner's
/// neighbour, where a fan triangulation would leave the polygon.
PolygonSoup l_prism() {
  const std::vector<Vec3> outline = {{2, 1, 0}, {1, 1, 0}, {1, 2, 0},
                                     {0, 2, 0}, {0, 0, 0}, {2, 0, 0}};
  PolygonSoup soup;
  for (const Vec3& p : outline) soup.points.push_back(p);
  for (const Vec3& p : outline) soup.points.push_back(p + Vec3(0, 0, 1));
  soup.polygons.push_back({5, 4, 3, 2, 1, 0});    // bottom, seen from below
  soup.polygons.push_back({6, 7, 8, 9, 10, 11});  // top
  for (int i = 0; i < 6; ++i) soup.polygons.push_back({i, (i + 1) % 6, (i + 1) % 6 + 6, i + 6});
  return soup;
}

TEST(Triangulate, NonConvexPolygonsComeOutRight) {
  int triangulated = 0;
  const Mesh mesh = triangulate_polygons(l_prism(), &triangulated);
  EXPECT_EQ(triangulated, 8);
  EXPECT_EQ(mesh.faces.size(), 2U * 4 + 6U * 2);
  EXPECT_NEAR(surface_area(mesh), 2 * 3 + 8, 1e-12);
  EXPECT_NEAR(signed_volume(mesh), 3, 1e-12);
  EXPECT_TRUE(check_solid(mesh).usable()) << describe_problems(check_solid(mesh));
}

TEST(Triangulate, SelfCrossingPolygonsAreRejected) {
  PolygonSoup bowtie;
  bowtie.points = {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  bowtie.polygons = {{0, 1, 2, 3}};
  EXPECT_THROW(triangulate_polygons(bowtie), InputError);
  PolygonSoup star;
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * std::numbers::pi * i / 5;
    star.points.emplace_back(std::cos(angle), std::sin(angle), 0);
  }
  star.polygons = {{0, 2, 4, 1, 3}};
  EXPECT_THROW(triangulate_polygons(star), InputError);
}

TEST(Triangulate, ReflexQuadUsesTheInnerDiagonal) {
  PolygonSoup dart;
  dart.points = {{0, 0, 0}, {2, 1, 0}, {0, 2, 0}, {1, 1, 0}};
  dart.polygons = {{0, 1, 2, 3}};
  const Mesh mesh = triangulate_polygons(dart);
  ASSERT_EQ(mesh.faces.size(), 2U);
  EXPECT_DOUBLE_EQ(surface_area(mesh), 1.0);  // the outer diagonal would cover area 3
  for (int f = 0; f < 2; ++f) EXPECT_GT(face_normal(mesh, f).z(), 0.0);  // as the polygon
}

TEST(Triangulate, TouchingOutlinesAreRejected) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 0, 0}, {2, 0, 0}};
  for (const std::vector<int>& polygon :
       std::vector<std::vector<int>>{{0, 1, 2, 3, 4},     // corner 4 lies on the edge 0-1
                                     {0, 1, 2, 3, 5},     // corners 1 and 5 coincide
                                     {0, 1, 2, 1, 3}}) {  // corner 1 twice, not in a row
    soup.polygons = {polygon};
    EXPECT_THROW(triangulate_polygons(soup), InputError) << ::testing::PrintToString(polygon);
  }
}

TEST(Triangulate, RepeatedCornersCollapse) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.polygons = {{0, 1, 1, 2, 0}, {0, 1, 0, 1}};
  const Mesh mesh = triangulate_polygons(soup);
  ASSERT_EQ(mesh.faces.size(), 2U);
  EXPECT_EQ(mesh.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh.faces[1][0], mesh.faces[1][2]);  // degenerate, left for the repair
}

// ---- checks -----------------------------------------------------------------------------

TEST(CheckSolid, ClosedSolidsAreUsable) {
  for (const Mesh& mesh : {tetrahedron(), cube(), torus()}) {
    const SolidCheck check = check_solid(mesh);
    EXPECT_TRUE(check.usable()) << describe_problems(check);
    EXPECT_TRUE(describe_problems(check).empty());
    ASSERT_EQ(check.components.size(), 1U);
    EXPECT_GT(check.components[0].signed_volume, 0.0);
  }
  EXPECT_EQ(check_solid(cube()).components[0].genus(), 0);
  EXPECT_EQ(check_solid(torus()).components[0].genus(), 1);
  EXPECT_DOUBLE_EQ(check_solid(cube(Vec3(5, 5, 5), 2)).components[0].signed_volume, 8.0);
}

TEST(CheckSolid, FaceOrderDoesNotMatter) {
  Mesh mesh = torus();
  std::mt19937 random(3);
  std::shuffle(mesh.faces.begin(), mesh.faces.end(), random);
  const SolidCheck check = check_solid(mesh);
  EXPECT_TRUE(check.intersections_tested);
  EXPECT_TRUE(check.usable()) << describe_problems(check);
}

TEST(CheckSolid, TwoSeparateCubesAreTwoComponents) {
  const SolidCheck check = check_solid(combined(cube(), cube(Vec3(2, 0, 0))));
  EXPECT_TRUE(check.usable()) << describe_problems(check);
  EXPECT_EQ(check.components.size(), 2U);
  EXPECT_TRUE(check.intersections_tested);
}

TEST(CheckSolid, HoleIsBoundary) {
  Mesh mesh = cube();
  mesh.faces.pop_back();
  const SolidCheck check = check_solid(mesh);
  EXPECT_FALSE(check.usable());
  EXPECT_EQ(check.boundary_edges, 3);
  EXPECT_FALSE(check.intersections_tested);
  EXPECT_FALSE(check.components[0].genus());
  EXPECT_NE(describe_problems(check).find("not a closed 2-manifold: 3 boundary edges"),
            std::string::npos);
}

TEST(CheckSolid, CubesSharingAnEdgeAreNonManifold) {
  Mesh mesh = combined(cube(), cube(Vec3(1, 1, 0)));
  merge_duplicate_vertices(mesh);
  const SolidCheck check = check_solid(mesh);
  EXPECT_FALSE(check.usable());
  EXPECT_EQ(check.non_manifold_edges, 1);
  EXPECT_EQ(check.non_manifold_vertices, 2);
  EXPECT_EQ(check.boundary_edges, 0);
  EXPECT_NE(describe_problems(check).find("1 non-manifold edge, 2 non-manifold vertices"),
            std::string::npos);
}

TEST(CheckSolid, CubesSharingAVertexHaveANonManifoldVertex) {
  Mesh mesh = combined(cube(), cube(Vec3(1, 1, 1)));
  merge_duplicate_vertices(mesh);
  const SolidCheck check = check_solid(mesh);
  EXPECT_EQ(check.non_manifold_vertices, 1);
  EXPECT_EQ(check.non_manifold_edges, 0);
  EXPECT_FALSE(check.usable());
}

TEST(CheckSolid, FlippedFaceIsMisoriented) {
  Mesh mesh = cube();
  std::swap(mesh.faces[0][1], mesh.faces[0][2]);
  const SolidCheck check = check_solid(mesh);
  EXPECT_EQ(check.misoriented_edges, 3);
  EXPECT_FALSE(check.usable());
  EXPECT_NE(describe_problems(check).find("disagree in orientation"), std::string::npos);
}

TEST(CheckSolid, ClosedManifoldIsTheTopologyPartOfTheCheck) {
  EXPECT_TRUE(is_closed_manifold(torus()));
  EXPECT_TRUE(is_closed_manifold(combined(cube(), cube(Vec3(2, 0, 0)))));
  // Interpenetrating cubes are a closed manifold: intersections are not its business.
  EXPECT_TRUE(is_closed_manifold(combined(cube(), cube(Vec3(0.5, 0.5, 0.5)))));
  Mesh hole = cube();
  hole.faces.pop_back();
  EXPECT_FALSE(is_closed_manifold(hole));
  Mesh flipped = cube();
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  EXPECT_FALSE(is_closed_manifold(flipped));
  Mesh pinched = combined(cube(), cube(Vec3(1, 1, 1)));
  merge_duplicate_vertices(pinched);
  EXPECT_FALSE(is_closed_manifold(pinched));
  Mesh edge = combined(cube(), cube(Vec3(1, 1, 0)));
  merge_duplicate_vertices(edge);
  EXPECT_FALSE(is_closed_manifold(edge));
}

// The counts the blocks stage and the validator take for defective meshes: each kind alone,
// and the same figures as check_solid's.
TEST(CheckSolid, ManifoldDefectsCountEachKindAsTheCheckDoes) {
  const auto expect_counts = [](const Mesh& mesh, ManifoldDefects expected) {
    const ManifoldDefects counted = count_manifold_defects(mesh);
    EXPECT_EQ(counted.boundary_edges, expected.boundary_edges);
    EXPECT_EQ(counted.non_manifold_edges, expected.non_manifold_edges);
    EXPECT_EQ(counted.misoriented_edges, expected.misoriented_edges);
    EXPECT_EQ(counted.non_manifold_vertices, expected.non_manifold_vertices);
    const SolidCheck check = check_solid(mesh);
    EXPECT_EQ(check.boundary_edges, counted.boundary_edges);
    EXPECT_EQ(check.non_manifold_edges, counted.non_manifold_edges);
    EXPECT_EQ(check.misoriented_edges, counted.misoriented_edges);
    EXPECT_EQ(check.non_manifold_vertices, counted.non_manifold_vertices);
    EXPECT_EQ(counted.none(), is_closed_manifold(mesh));
  };
  expect_counts(torus(), {});
  Mesh hole = cube();
  hole.faces.pop_back();
  expect_counts(hole, {.boundary_edges = 3});
  Mesh flipped = cube();
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  expect_counts(flipped, {.misoriented_edges = 3});
  Mesh corner = combined(cube(), cube(Vec3(1, 1, 1)));
  merge_duplicate_vertices(corner);
  expect_counts(corner, {.non_manifold_vertices = 1});
  // Four faces on the shared edge; its two ends are each two fans.
  Mesh edge = combined(cube(), cube(Vec3(1, 1, 0)));
  merge_duplicate_vertices(edge);
  expect_counts(edge, {.non_manifold_edges = 1, .non_manifold_vertices = 2});
}
TEST(CheckSolid, InterpenetratingCubesIntersect) {
  const SolidCheck check = check_solid(combined(cube(), cube(Vec3(0.5, 0.5, 0.5))));
  EXPECT_TRUE(check.closed_manifold());
  EXPECT_GT(check.intersecting_face_pairs, 0);
  ASSERT_EQ(check.intersecting_components.size(), 1U);
  EXPECT_EQ(check.intersecting_components[0], (std::pair<int, int>{0, 1}));
  EXPECT_FALSE(check.usable());
  EXPECT_NE(describe_problems(check).find("components 1 and 2 intersect"), std::string::npos);
}

TEST(CheckSolid, FoldedCubeSelfIntersects) {
  Mesh mesh = cube();
  mesh.vertices[7] = Vec3(0.4, 0.3, -0.5);  // the top corner pushed through the bottom
  const SolidCheck check = check_solid(mesh);
  EXPECT_TRUE(check.closed_manifold());
  EXPECT_GT(check.intersecting_face_pairs, 0);
  EXPECT_TRUE(check.intersecting_components.empty());
  EXPECT_FALSE(check.usable());
}

TEST(CheckSolid, ACavityFacingIntoItselfIsPartOfTheSolid) {
  // A hollow cube: the inner cube's faces point into the cavity, away from the material.
  const SolidCheck hollow =
      check_solid(combined(cube(Vec3::Zero(), 3), inverted(cube(Vec3(1, 1, 1)))));
  EXPECT_EQ(hollow.intersecting_face_pairs, 0);
  ASSERT_EQ(hollow.nested_components.size(), 1U);
  EXPECT_EQ(hollow.nested_components[0], (std::pair<int, int>{1, 0}));
  ASSERT_EQ(hollow.components.size(), 2U);
  EXPECT_EQ(hollow.components[0].depth, 0);
  EXPECT_EQ(hollow.components[1].depth, 1);
  EXPECT_EQ(hollow.misoriented_components(), 0);
  EXPECT_TRUE(hollow.usable()) << describe_problems(hollow);
  // Facing out of it, the inner cube is a part inside the solid, or a cavity turned inside
  // out: refused either way.
  const SolidCheck nested = check_solid(combined(cube(Vec3::Zero(), 3), cube(Vec3(1, 1, 1))));
  EXPECT_EQ(nested.misoriented_components(), 1);
  EXPECT_FALSE(nested.usable());
  EXPECT_NE(
      describe_problems(nested).find("component 2 lies inside another component but faces outward"),
      std::string::npos)
      << describe_problems(nested);
  // A part inside the cavity (depth 2) faces outward again.
  const SolidCheck island = check_solid(combined(
      combined(cube(Vec3::Zero(), 5), inverted(cube(Vec3(1, 1, 1), 3))), cube(Vec3(2, 2, 2))));
  ASSERT_EQ(island.components.size(), 3U);
  EXPECT_EQ(island.components[2].depth, 2);
  EXPECT_TRUE(island.usable()) << describe_problems(island);
}

TEST(CheckSolid, InvertedCubeIsInward) {
  const SolidCheck check = check_solid(inverted(cube()));
  EXPECT_TRUE(check.closed_manifold());
  EXPECT_EQ(check.misoriented_components(), 1);
  EXPECT_FALSE(check.usable());
  EXPECT_NE(describe_problems(check).find("oriented inward"), std::string::npos);
}

TEST(CheckSolid, EmptyMeshIsNotUsable) {
  EXPECT_FALSE(check_solid(Mesh{}).usable());
  EXPECT_EQ(describe_problems(check_solid(Mesh{})), "no faces");
}

// ---- repairs ----------------------------------------------------------------------------

TEST(Repair, UnreferencedVerticesAreRemoved) {
  Mesh mesh = cube();
  mesh.vertices.insert(mesh.vertices.begin(), Vec3(9, 9, 9));
  for (Triangle& t : mesh.faces) {
    for (int& v : t) ++v;
  }
  mesh.vertices.emplace_back(7, 7, 7);
  EXPECT_EQ(remove_unreferenced_vertices(mesh), 2);
  EXPECT_EQ(mesh.vertices, cube().vertices);
  EXPECT_EQ(mesh.faces, cube().faces);
}

/// A cube whose +x side uses its own copies of its four corners: open along the seam.
Mesh cube_with_seam() {
  Mesh mesh = cube();
  for (int v : {1, 3, 5, 7}) mesh.vertices.push_back(mesh.vertices[v]);
  for (int f : {10, 11}) {
    for (int& v : mesh.faces[f]) v = 8 + (v - 1) / 2;
  }
  return mesh;
}

TEST(Repair, DuplicateVerticesAlongASeamAreMerged) {
  Mesh mesh = cube_with_seam();
  EXPECT_EQ(check_solid(mesh).boundary_edges, 8);
  EXPECT_EQ(merge_duplicate_vertices(mesh), 4);
  EXPECT_EQ(mesh.vertices.size(), 8U);
  EXPECT_TRUE(check_solid(mesh).usable());
}

TEST(Repair, VerticesWithinTheToleranceAreWeldedIntoTheLowestIndex) {
  Mesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1e-13, 0, 0), Vec3(2e-13, 1e-13, 0)};
  mesh.faces = {{0, 1, 3}, {2, 1, 3}};
  // 0-2 and 2-3 are within 1e-13 on every axis, 0-3 is not: one chain all the same.
  EXPECT_EQ(weld_close_vertices(mesh, 1e-13), 2);
  ASSERT_EQ(mesh.vertices.size(), 2U);
  EXPECT_EQ(mesh.vertices[0], Vec3(0, 0, 0));
  EXPECT_EQ(mesh.faces[0], (Triangle{0, 1, 0}));
  EXPECT_EQ(weld_close_vertices(mesh, 0.5), 0);  // 0 and 1 are 1 apart
}

// A cube whose corner was copied an ulp away for one face, as rotating can leave a block:
// open until the copy is welded back.
TEST(Repair, RoundingNoiseIsWeldedWhenThatMakesTheSolidUsable) {
  Mesh mesh = cube();
  const int copy = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(
      Vec3(std::nextafter(mesh.vertices[0].x(), 1.0), mesh.vertices[0].y(), mesh.vertices[0].z()));
  for (int k = 0; k < 3; ++k) {
    if (mesh.faces[0][k] == 0) mesh.faces[0][k] = copy;
  }
  ASSERT_FALSE(check_solid(mesh).usable());
  const std::optional<Mesh> welded = mend_rounding_noise(mesh);
  ASSERT_TRUE(welded);
  EXPECT_TRUE(check_solid(*welded).usable());
  EXPECT_EQ(welded->vertices.size(), cube().vertices.size());
  EXPECT_FALSE(mend_rounding_noise(cube()));  // nothing that close
}

// The unit cube with a vertex C inserted on its edge (1,0,1)-(1,1,1): the side face P-Q-X
// along it (in the plane x = 1) becomes P-C-X, C-Q-X and the sliver P-Q-C. With C an ulp above
// the top (z = 1 + ulp, still in x = 1), the sliver lies over the side faces: a fold, as
// rotating a block can leave one whose corner lay a few ulps from its longest edge.
Mesh cube_with_folded_sliver() {
  Mesh mesh = cube();
  const auto vertex_at = [&](const Vec3& p) {
    return static_cast<int>(std::find(mesh.vertices.begin(), mesh.vertices.end(), p) -
                            mesh.vertices.begin());
  };
  const int a = vertex_at(Vec3(1, 0, 1)), b = vertex_at(Vec3(1, 1, 1));
  const int c = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(1.0, 0.5, std::nextafter(1.0, 2.0));
  for (Triangle& t : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int p = t[k], q = t[(k + 1) % 3], x = t[(k + 2) % 3];
      if (std::minmax(p, q) != std::minmax(a, b) || mesh.vertices[x].x() != 1.0) continue;
      t = {p, c, x};
      mesh.faces.push_back({c, q, x});
      mesh.faces.push_back({p, q, c});
      return mesh;
    }
  }
  ADD_FAILURE() << "no side face along A-B";
  return mesh;
}

TEST(Repair, AThinFaceIsFlippedAwayAcrossItsLongestEdge) {
  Mesh mesh = cube_with_folded_sliver();
  const std::size_t faces = mesh.faces.size();
  const Triangle sliver = mesh.faces.back();
  const auto thin = [&](const Mesh& /*mesh*/, const Triangle& t) {
    return std::set<int>(t.begin(), t.end()) == std::set<int>(sliver.begin(), sliver.end());
  };
  EXPECT_EQ(flip_thin_faces(mesh, thin), 1);
  EXPECT_EQ(mesh.faces.size(), faces);
  EXPECT_EQ(std::count(mesh.faces.begin(), mesh.faces.end(), sliver), 0);
  EXPECT_TRUE(check_solid(mesh).closed_manifold());
  EXPECT_EQ(flip_thin_faces(mesh, thin), 0);  // nothing thin is left
}

TEST(Repair, AFaceRoundingFoldedOverIsMendedByAFlip) {
  const Mesh folded = cube_with_folded_sliver();
  const SolidCheck before = check_solid(folded);
  ASSERT_TRUE(before.closed_manifold());
  ASSERT_GT(before.intersecting_face_pairs, 0);
  const std::optional<Mesh> mended = mend_rounding_noise(folded);
  ASSERT_TRUE(mended);
  EXPECT_TRUE(check_solid(*mended).usable());
  EXPECT_EQ(mended->vertices, folded.vertices);  // flipped, nothing welded or moved
  EXPECT_NEAR(signed_volume(*mended), 1.0, 1e-15);
  EXPECT_FALSE(mend_rounding_noise(cube()));  // usable as it is
}

TEST(Repair, DegenerateFacesThatCancelAreRemoved) {
  Mesh mesh = cube();
  mesh.faces.push_back({0, 0, 5});        // repeated index
  mesh.vertices.emplace_back(0.5, 0, 0);  // a zero-area fin on the edge 0-1
  mesh.faces.push_back({0, 1, 8});
  mesh.faces.push_back({8, 1, 0});
  EXPECT_EQ(check_solid(mesh).degenerate_faces, 3);
  EXPECT_EQ(cancelling_zero_area_faces(mesh), (std::vector<int>{13, 14}));  // the fin
  EXPECT_EQ(remove_degenerate_faces(mesh), 3);
  EXPECT_EQ(mesh.faces, cube().faces);
  EXPECT_EQ(remove_unreferenced_vertices(mesh), 1);
}

TEST(Repair, ZeroAreaCapNeededToStayClosedIsKept) {
  // Split the bottom triangle {0, 2, 1} at the midpoint m of its edge 0-1 (a T-junction with
  // the side face {0, 1, 4}) and close the crack with the zero-area cap {0, m, 1}.
  Mesh mesh = cube();
  mesh.vertices.emplace_back(0.5, 0, 0);
  mesh.faces[0] = {0, 2, 8};
  mesh.faces.push_back({8, 2, 1});
  mesh.faces.push_back({0, 8, 1});
  const SolidCheck before = check_solid(mesh);
  ASSERT_TRUE(before.closed_manifold()) << describe_problems(before);
  EXPECT_EQ(before.degenerate_faces, 1);
  EXPECT_TRUE(cancelling_zero_area_faces(mesh).empty());
  EXPECT_EQ(remove_degenerate_faces(mesh), 0);
  EXPECT_FALSE(check_solid(mesh).usable());
  EXPECT_NE(describe_problems(check_solid(mesh)).find("1 degenerate (zero-area) face"),
            std::string::npos);
}

TEST(Repair, InwardComponentsAreFlipped) {
  Mesh mesh =
      combined(combined(inverted(cube()), cube(Vec3(3, 0, 0))), inverted(cube(Vec3(-3, 0, 0))));
  EXPECT_EQ(orient_outward(mesh), 2);
  const SolidCheck check = check_solid(mesh);
  EXPECT_TRUE(check.usable()) << describe_problems(check);
  EXPECT_EQ(orient_outward(mesh), 0);
}

TEST(Repair, OnlyComponentsOutsideCavitiesAreFlipped) {
  // An inverted hollow cube whose cavity faces into itself: the outer cube is flipped.
  Mesh hollow = combined(inverted(cube(Vec3::Zero(), 3)), inverted(cube(Vec3(1, 1, 1))));
  EXPECT_EQ(orient_outward(hollow), 1);
  EXPECT_TRUE(check_solid(hollow).usable()) << describe_problems(check_solid(hollow));
  // A cube inside a cube, both outward: which it is (a cavity or a part left inside) is not
  // guessed; the check refuses it.
  Mesh nested = combined(cube(Vec3::Zero(), 3), cube(Vec3(1, 1, 1)));
  EXPECT_EQ(orient_outward(nested), 0);
  EXPECT_FALSE(check_solid(nested).usable());
}

TEST(Repair, OpenComponentIsNotFlipped) {
  Mesh mesh = inverted(cube());
  mesh.faces.pop_back();
  EXPECT_EQ(orient_outward(mesh), 0);
}

TEST(Repair, RepairSolidFixesOnlyWhatTheModeAllows) {
  Mesh mesh = inverted(cube_with_seam());
  mesh.faces.push_back({2, 2, 3});
  mesh.vertices.emplace_back(4, 4, 4);
  Mesh strict = mesh;

  const RepairReport report = repair_solid(mesh);
  EXPECT_EQ(report.unreferenced_vertices_removed, 1);
  EXPECT_EQ(report.duplicate_vertices_merged, 4);
  EXPECT_EQ(report.degenerate_faces_removed, 1);
  EXPECT_EQ(report.components_flipped, 1);
  EXPECT_FALSE(report.nothing_fixed());
  EXPECT_TRUE(check_solid(mesh).usable());

  const RepairReport strict_report = repair_solid(strict, RepairMode::strict);
  EXPECT_EQ(strict_report.duplicate_vertices_merged, 4);
  EXPECT_EQ(strict_report.degenerate_faces_removed, 0);
  EXPECT_EQ(strict_report.components_flipped, 0);
  const SolidCheck check = check_solid(strict);
  EXPECT_EQ(check.degenerate_faces, 1);
  EXPECT_EQ(check.misoriented_components(), 1);
  EXPECT_FALSE(check.usable());
}

// ---- loading ----------------------------------------------------------------------------

// The message of the InputError load_solid throws for `path` (a test failure, and "", when it
// loads instead).
std::string load_error(const fs::path& path, const LoadOptions& options = {}) {
  try {
    load_solid(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded; expected an InputError";
  return {};
}

TEST(LoadSolid, RepairsAndReportsOrRejectsNamingTheFile) {
  const fs::path dir = test::scratch_dir("mesh-load-solid");
  write_mesh(inverted(cube()), dir / "inverted.off");
  const LoadedMesh loaded = load_solid(dir / "inverted.off");
  EXPECT_EQ(loaded.report.components_flipped, 1);
  EXPECT_TRUE(loaded.check.usable());
  EXPECT_GT(signed_volume(loaded.mesh), 0.0);

  // Strict mode must not fix the orientation.
  const std::string inward = load_error(dir / "inverted.off", {RepairMode::strict});
  EXPECT_NE(inward.find("inverted.off: 1 component is oriented inward"), std::string::npos)
      << inward;

  Mesh open = cube();
  open.faces.resize(10);
  write_mesh(open, dir / "open.stl");
  const std::string open_error = load_error(dir / "open.stl");
  EXPECT_NE(open_error.find("open.stl: not a closed 2-manifold: 4 boundary edges"),
            std::string::npos)
      << open_error;
}

// Closed parts pushed into each other (a figure whose arms are separate shells): the solid
// is their union, which load_solid computes exactly rather than refuse the mesh.
TEST(LoadSolid, IntersectingPartsAreUnited) {
  const fs::path path = test::scratch_dir("mesh-load-united") / "overlapping.obj";
  // Two unit cubes that share a cube of side 1/2: the union holds 2 - 1/8.
  write_mesh(combined(cube(), cube(Vec3(0.5, 0.5, 0.5))), path);
  const LoadedMesh loaded = load_solid(path);
  EXPECT_EQ(loaded.report.parts_united, 2);
  EXPECT_TRUE(loaded.check.usable());
  ASSERT_EQ(loaded.check.components.size(), 1U);
  EXPECT_NEAR(signed_volume(loaded.mesh), 1.875, 1e-12);

  // Strict loading, and loading told not to unite, refuse the parts.
  for (const LoadOptions& options :
       {LoadOptions{.repair = RepairMode::strict}, LoadOptions{.unite_parts = false}}) {
    const std::string message = load_error(path, options);
    EXPECT_NE(message.find("components 1 and 2 intersect each other"), std::string::npos)
        << message;
  }
}

// Two cubes that touch along part of an edge only: their union would be pinched there.
TEST(LoadSolid, PartsWhoseUnionIsPinchedAreRefusedSayingSo) {
  const fs::path path = test::scratch_dir("mesh-load-pinched") / "touching.obj";
  write_mesh(combined(cube(), cube(Vec3(1, 1, -0.5))), path);
  const std::string message = load_error(path);
  EXPECT_NE(message.find("components 1 and 2 intersect each other"), std::string::npos) << message;
  EXPECT_NE(message.find("tried here: their exact union is no closed 2-manifold solid"),
            std::string::npos)
      << message;
}

// Parts laid against each other that share the corners where they touch (voxels, bodies of an
// assembly): once coincident vertices are merged, four faces meet at each edge of the contact.
TEST(Repair, AFaceAndItsReverseGoAsTheWallBetweenPartsThatTouch) {
  Mesh mesh = combined(cube(), cube(Vec3(1, 0, 0)));
  const RepairReport report = repair_solid(mesh);
  EXPECT_EQ(report.opposite_faces_removed, 4);  // the two triangles of the shared side, twice
  const SolidCheck check = check_solid(mesh);
  EXPECT_TRUE(check.usable());
  ASSERT_EQ(check.components.size(), 1U);
  EXPECT_NEAR(signed_volume(mesh), 2.0, 1e-12);

  Mesh strict = combined(cube(), cube(Vec3(1, 0, 0)));
  EXPECT_EQ(repair_solid(strict, RepairMode::strict).opposite_faces_removed, 0);
  EXPECT_GT(check_solid(strict).non_manifold_edges, 0);
}

TEST(SeparateTouchingParts, FacesAroundASharedEdgePairUpByTheSolidBetweenThem) {
  // The shared side is split along different diagonals, so no face cancels another.
  Mesh mesh = combined(cube(), box_mesh_other_diagonals(Vec3(1, 0, 0), Vec3(2, 1, 1)));
  repair_solid(mesh);
  ASSERT_EQ(check_solid(mesh).non_manifold_edges, 4);

  const SeparatedParts separated = separate_touching_parts(mesh);
  EXPECT_EQ(separated.edges_separated, 4);
  EXPECT_EQ(separated.vertices_copied, 4);
  EXPECT_EQ(separated.mesh.faces.size(), mesh.faces.size());
  const SolidCheck check = check_solid(separated.mesh);
  EXPECT_TRUE(check.closed_manifold());
  ASSERT_EQ(check.components.size(), 2U);
  for (const ComponentCheck& part : check.components) EXPECT_NEAR(part.signed_volume, 1.0, 1e-12);
  ASSERT_TRUE(parts_can_be_united(check));
  const std::optional<UnitedParts> united = unite_intersecting_parts(separated.mesh, check);
  ASSERT_TRUE(united);
  EXPECT_EQ(united->check.components.size(), 1U);
  EXPECT_NEAR(signed_volume(united->mesh), 2.0, 1e-12);
}

// Four cubes in a square, each side split unlike its neighbour's, listed so that the first two
// touch along an edge only: that pair has no 2-manifold union, the square has.
TEST(LoadSolid, PartsThatTouchFaceToFaceAreUnitedAndAnEdgeContactIsRefused) {
  const fs::path dir = test::scratch_dir("mesh-load-touching");
  Mesh square = combined(cube(), cube(Vec3(1, 1, 0)));
  square = combined(std::move(square), box_mesh_other_diagonals(Vec3(1, 0, 0), Vec3(2, 1, 1)));
  square = combined(std::move(square), box_mesh_other_diagonals(Vec3(0, 1, 0), Vec3(1, 2, 1)));
  write_mesh(square, dir / "square.obj");
  const LoadedMesh loaded = load_solid(dir / "square.obj");
  EXPECT_EQ(loaded.report.parts_united, 4);
  EXPECT_TRUE(loaded.check.usable());
  ASSERT_EQ(loaded.check.components.size(), 1U);
  EXPECT_NEAR(signed_volume(loaded.mesh), 4.0, 1e-12);

  write_mesh(combined(cube(), cube(Vec3(1, 1, 0))), dir / "diagonal.obj");
  const std::string message = load_error(dir / "diagonal.obj");
  EXPECT_NE(message.find("1 non-manifold edge, 2 non-manifold vertices (the first at (1, 1, 0.5))"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("tried here: their exact union is no closed 2-manifold solid"),
            std::string::npos)
      << message;
  EXPECT_NE(load_error(dir / "square.obj", {.repair = RepairMode::strict}).find("non-manifold"),
            std::string::npos);
  // Where parts touch, the scan repair cuts nothing: they are united as they are.
  const LoadedMesh scan = load_solid(dir / "square.obj", {.repair_scan = true});
  EXPECT_EQ(scan.report.parts_united, 4);
  EXPECT_EQ(scan.report.non_manifold_cut, 0);
  EXPECT_NEAR(signed_volume(scan.mesh), 4.0, 1e-12);
}

TEST(UniteParts, EachGroupOfIntersectingPartsBecomesOneAndTheOthersStay) {
  // Two overlapping cubes, a cube apart, and a cube with a smaller one through its corner
  // (overlap 0.7^3), in an order that mixes the groups.
  Mesh mesh = combined(cube(), cube(Vec3(6, 0, 0)));
  mesh = combined(std::move(mesh), cube(Vec3(3, 0, 0)));
  mesh = combined(std::move(mesh), cube(Vec3(0.5, 0.5, 0.5)));
  mesh = combined(std::move(mesh), cube(Vec3(6.3, 0.3, 0.3), 0.9));
  const SolidCheck check = check_solid(mesh);
  ASSERT_TRUE(parts_can_be_united(check));
  const std::optional<UnitedParts> united = unite_intersecting_parts(mesh, check);
  ASSERT_TRUE(united);
  EXPECT_EQ(united->parts_united, 4);
  EXPECT_EQ(united->unions, 2);
  const SolidCheck after = check_solid(united->mesh);
  EXPECT_TRUE(after.usable());
  EXPECT_EQ(after.components.size(), 3U);
  EXPECT_EQ(united->check.components.size(), 3U);
  EXPECT_TRUE(united->check.usable());
  EXPECT_NEAR(signed_volume(united->mesh), 1.875 + 1.0 + (1.0 + 0.729 - 0.343), 1e-12);
}

TEST(UniteParts, PartsOnACommonPlaneAndStackedSpheresAreUnited) {
  // Faces of the two boxes overlap in the planes y = 0, y = 1, z = 0 and z = 1.
  const Mesh slid = combined(cube(), cube(Vec3(0.5, 0, 0)));
  const std::optional<UnitedParts> box = unite_intersecting_parts(slid, check_solid(slid));
  ASSERT_TRUE(box);
  EXPECT_NEAR(signed_volume(box->mesh), 1.5, 1e-12);
  EXPECT_EQ(check_solid(box->mesh).components.size(), 1U);

  const Mesh stack = test::stacked_spheres();
  const SolidCheck check = check_solid(stack);
  ASSERT_TRUE(parts_can_be_united(check));
  const std::optional<UnitedParts> united = unite_intersecting_parts(stack, check);
  ASSERT_TRUE(united);
  EXPECT_EQ(united->parts_united, 3);
  const double sum = signed_volume(stack);
  const double v = signed_volume(united->mesh);
  EXPECT_LT(v, sum);
  EXPECT_GT(v, 0.9 * sum);  // the caps the spheres share are small
}

TEST(UniteParts, APartCrossingItselfOrACavityWallCrossingAPartIsNotUnited) {
  Mesh folded = cube();
  folded.vertices[7] = Vec3(0.4, 0.3, -0.5);  // the top corner pushed through the bottom
  const SolidCheck crossing = check_solid(combined(folded, cube(Vec3(0.5, 0.5, 0.5))));
  EXPECT_GT(crossing.intersecting_face_pairs_within_components, 0);
  EXPECT_FALSE(parts_can_be_united(crossing));
  // A cavity whose wall pokes out of the solid around it: the solid is undefined there.
  const SolidCheck cavity =
      check_solid(combined(cube(Vec3::Zero(), 3), inverted(cube(Vec3(2.5, 1, 1)))));
  EXPECT_FALSE(cavity.intersecting_components.empty());
  EXPECT_FALSE(parts_can_be_united(cavity));
  EXPECT_FALSE(parts_can_be_united(check_solid(cube())));
}

TEST(LoadSolid, StlIsMergedEvenInStrictMode) {
  const fs::path path = test::scratch_dir("mesh-load-stl") / "cube.stl";
  write_mesh(cube(), path);
  const LoadedMesh loaded = load_solid(path, {RepairMode::strict});
  EXPECT_EQ(loaded.mesh.vertices.size(), 8U);
  EXPECT_EQ(loaded.report.duplicate_vertices_merged, 28);
}

TEST(LoadSolid, PolygonMeshIsTriangulated) {
  const fs::path path =
      write_text("load-polygons", "cube.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                 "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const LoadedMesh loaded = load_solid(path);
  EXPECT_EQ(loaded.report.polygons_triangulated, 6);
  EXPECT_EQ(loaded.mesh.faces.size(), 12U);
  EXPECT_NEAR(signed_volume(loaded.mesh), 1.0, 1e-15);
}

// ---- holes ------------------------------------------------------------------------------

// The mesh without the faces `drop` selects, with the vertices they alone used removed.
template <class Drop>
Mesh without_faces(Mesh mesh, Drop drop) {
  std::erase_if(mesh.faces, [&](const Triangle& t) { return drop(mesh, t); });
  remove_unreferenced_vertices(mesh);
  return mesh;
}

Mesh cube_without_top() {
  return without_faces(cube(), [](const Mesh& m, const Triangle& t) {
    return std::all_of(t.begin(), t.end(), [&](int v) { return m.vertices[v].z() == 1.0; });
  });
}

bool has_directed_edge(const Mesh& mesh, int from, int to) {
  return std::any_of(mesh.faces.begin(), mesh.faces.end(), [&](const Triangle& t) {
    for (int i = 0; i < 3; ++i) {
      if (t[i] == from && t[(i + 1) % 3] == to) return true;
    }
    return false;
  });
}

TEST(FillHoles, AnOpenTopIsClosedFlatWithTheCubesVolume) {
  Mesh open = cube_without_top();
  const std::vector<std::vector<int>> holes = simple_holes(open);
  ASSERT_EQ(holes.size(), 1U);
  ASSERT_EQ(holes[0].size(), 4U);
  // Listed the way the closing faces run: against the faces along the boundary.
  for (std::size_t i = 0; i < 4; ++i) {
    const int from = holes[0][i];
    const int to = holes[0][(i + 1) % 4];
    EXPECT_TRUE(has_directed_edge(open, to, from)) << i;
    EXPECT_FALSE(has_directed_edge(open, from, to)) << i;
  }
  const HoleFilling filling = fill_holes(open);
  EXPECT_EQ(filling.holes_filled, 1);
  EXPECT_EQ(filling.faces_added, 2);
  EXPECT_EQ(filling.holes_left, 0);
  EXPECT_TRUE(check_solid(open).usable()) << describe_problems(check_solid(open));
  EXPECT_NEAR(signed_volume(open), 1.0, 1e-15);
}

// A sphere cut below its equator: faces with two edges on the jagged boundary hang into the
// hole, and a triangulation of the boundary alone would put their third edge in a second face.
// A cap cut off a sphere: the flat patch loses the cap's volume, the faired one continues the
// sphere over the hole with new vertices.
TEST(FillHoles, AFairedPatchContinuesTheCurvedSurface) {
  const Mesh ball = shapes::sphere({1.0, 3});
  Mesh capless = ball;
  std::erase_if(capless.faces, [&](const Triangle& t) {
    return capless.vertices[t[0]].z() + capless.vertices[t[1]].z() + capless.vertices[t[2]].z() >
           3 * 0.8;
  });
  const double sphere = signed_volume(ball);
  Mesh flat = capless;
  ASSERT_EQ(fill_holes(flat).holes_filled, 1);
  EXPECT_EQ(flat.vertices.size(), ball.vertices.size());
  const HoleFilling faired = fill_holes(capless, HolePatch::faired);
  EXPECT_EQ(faired.holes_filled, 1);
  EXPECT_GT(capless.vertices.size(), ball.vertices.size());
  EXPECT_TRUE(check_solid(capless).usable()) << describe_problems(check_solid(capless));
  EXPECT_LT(std::abs(signed_volume(capless) - sphere), 0.2 * (sphere - signed_volume(flat)));
  // A hole the selection turns down stays open.
  Mesh unselected = ball;
  unselected.faces.pop_back();
  EXPECT_EQ(fill_holes(unselected, HolePatch::faired, [](const std::vector<int>&) { return false; })
                .holes_filled,
            0);
}

TEST(FillHoles, AJaggedBoundaryIsClosedWithoutAddingAnEdgeTwice) {
  for (const int subdivisions : {2, 4}) {
    Mesh open =
        without_faces(shapes::sphere({1.0, subdivisions}), [](const Mesh& m, const Triangle& t) {
          const double z =
              (m.vertices[t[0]].z() + m.vertices[t[1]].z() + m.vertices[t[2]].z()) / 3.0;
          return z > -0.3;
        });
    const std::size_t vertices = open.vertices.size();
    const std::vector<std::vector<int>> holes = simple_holes(open);
    ASSERT_EQ(holes.size(), 1U);
    const HoleFilling filling = fill_holes(open);
    EXPECT_EQ(filling.holes_filled, 1);
    EXPECT_EQ(filling.faces_added, static_cast<int>(holes[0].size()) - 2);
    EXPECT_EQ(open.vertices.size(), vertices);  // no new vertex
    const SolidCheck check = check_solid(open);
    EXPECT_TRUE(check.usable()) << subdivisions << ": " << describe_problems(check);
    EXPECT_GT(signed_volume(open), 0.0);
  }
}

// Two triangles gone that share one corner: the boundary passes it twice, and which way each
// loop turns there is not known, so neither is closed.
TEST(FillHoles, HolesThatTouchAtACornerStayOpen) {
  Mesh mesh = cube();
  std::optional<std::pair<int, int>> pair;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()) && !pair; ++f) {
    for (int g = f + 1; g < static_cast<int>(mesh.faces.size()) && !pair; ++g) {
      int shared = 0;
      for (int v : mesh.faces[f])
        shared += static_cast<int>(std::count(mesh.faces[g].begin(), mesh.faces[g].end(), v));
      if (shared == 1) pair = std::pair{f, g};
    }
  }
  ASSERT_TRUE(pair);
  mesh.faces.erase(mesh.faces.begin() + pair->second);
  mesh.faces.erase(mesh.faces.begin() + pair->first);
  EXPECT_TRUE(simple_holes(mesh).empty());
  const HoleFilling filling = fill_holes(mesh);
  EXPECT_EQ(filling.holes_filled, 0);
  EXPECT_EQ(mesh.faces.size(), 10U);
  EXPECT_EQ(check_solid(mesh).boundary_edges, 6);
}

TEST(LoadSolid, HolesAreFilledOnlyWhenAskedAndSaidSo) {
  const fs::path path = test::scratch_dir("mesh-load-holes") / "open.obj";
  write_mesh(cube_without_top(), path);
  const std::string refused = load_error(path);
  EXPECT_NE(refused.find("4 boundary edges"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--fill-holes closes holes"), std::string::npos) << refused;

  const LoadedMesh loaded = load_solid(path, {.fill_holes = true});
  EXPECT_TRUE(loaded.check.usable());
  EXPECT_EQ(loaded.report.holes_filled, 1);
  EXPECT_EQ(loaded.report.hole_faces_added, 2);
  EXPECT_NEAR(signed_volume(loaded.mesh), 1.0, 1e-15);
  const std::string text = format_text(mesh_info(loaded, "open.obj", Unit::mm));
  EXPECT_NE(text.find("1 hole filled, 2 faces added to fill them"), std::string::npos) << text;

  // Strict mode fills nothing, and does not suggest it.
  const std::string strict = load_error(path, {.repair = RepairMode::strict, .fill_holes = true});
  EXPECT_NE(strict.find("4 boundary edges"), std::string::npos) << strict;
  EXPECT_EQ(strict.find("--fill-holes"), std::string::npos) << strict;
}

TEST(MeshInfo, FiguresInModelUnitsAndMillimetres) {
  LoadedMesh loaded;
  loaded.mesh = combined(cube(), cube(Vec3(2, 0, 0), 2));
  loaded.check = check_solid(loaded.mesh);
  loaded.report.unreferenced_vertices_removed = 3;
  const MeshInfo info = mesh_info(loaded, "two.obj", Unit::cm);
  EXPECT_EQ(info.faces, 24);
  EXPECT_EQ(info.components.size(), 2U);
  EXPECT_DOUBLE_EQ(info.volume, 9.0);
  EXPECT_DOUBLE_EQ(info.surface_area, 6.0 + 24.0);
  const std::string text = format_text(info);
  EXPECT_NE(text.find("2 (2 of genus 0)"), std::string::npos) << text;
  EXPECT_NE(text.find("4 x 2 x 2 cm = 40 x 20 x 20 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("9000 mm^3"), std::string::npos) << text;
  EXPECT_NE(text.find("3 unreferenced vertices removed"), std::string::npos) << text;
  const nlohmann::json json = to_json(info);
  EXPECT_EQ(json["faces"], 24);
  EXPECT_EQ(json["size_mm"][0], 40.0);
  EXPECT_DOUBLE_EQ(json["components"][1]["volume"].get<double>(), 8.0);
  EXPECT_EQ(json["fixed"]["unreferenced_vertices_removed"], 3);
}

TEST(ScanRepair, SpecksBelowTheFractionAreRemovedWithTheirVertices) {
  Mesh mesh = combined(combined(cube(), cube(Vec3(3, 0, 0), 0.01)), cube(Vec3(5, 0, 0), 0.1));
  const SpeckRemoval removal = remove_specks(mesh, 1e-5);  // 1e-6 and 1e-3 of the unit cube
  EXPECT_EQ(removal.specks_removed, 1);
  EXPECT_EQ(removal.faces_removed, 12);
  EXPECT_EQ(mesh.faces.size(), 24U);
  EXPECT_EQ(mesh.vertices.size(), 16U);
  EXPECT_NEAR(signed_volume(mesh), 1.001, 1e-12);
  EXPECT_EQ(remove_specks(mesh, 1e-5).specks_removed, 0);
}

TEST(ScanRepair, ASpikeThroughTheSurfaceIsRemeshedAway) {
  Mesh pierced = test::pierced_sphere();
  ASSERT_GT(check_solid(pierced).intersecting_face_pairs_within_components, 0);
  ASSERT_TRUE(remove_self_intersections(pierced));
  const SolidCheck check = check_solid(pierced);
  EXPECT_TRUE(check.usable()) << describe_problems(check);
  EXPECT_NEAR(signed_volume(pierced), signed_volume(shapes::sphere({1.0, 3})), 0.05);
}

TEST(ScanRepair, AFinIsCutOutAndTheCutClosedLeavingOtherHolesOpen) {
  Mesh mesh = test::finned_sphere();
  const Vec3 far_side = -mesh.vertices[mesh.faces[0][0]];
  const auto far_face = std::find_if(mesh.faces.begin(), mesh.faces.end(), [&](const Triangle& t) {
    return (mesh.vertices[t[0]] - far_side).norm() < 1e-9;
  });
  ASSERT_NE(far_face, mesh.faces.end());
  mesh.faces.erase(far_face);  // a hole the cut does not reach
  ASSERT_EQ(check_solid(mesh).non_manifold_edges, 1);

  const NonManifoldCut cut = cut_out_non_manifold(mesh);
  EXPECT_EQ(cut.edges, 1);
  EXPECT_EQ(cut.vertices, 0);
  EXPECT_GE(cut.faces_removed, 10);  // the fin and the fans of its two corners on the sphere
  EXPECT_EQ(cut.holes_filled, 1);
  EXPECT_GT(cut.faces_added, 0);
  EXPECT_EQ(cut.pockets_removed, 0);
  EXPECT_TRUE(cut.complete);
  const SolidCheck check = check_solid(mesh);
  EXPECT_EQ(check.boundary_edges, 3) << describe_problems(check);
  EXPECT_EQ(check.non_manifold_edges + check.non_manifold_vertices, 0);
  EXPECT_EQ(check.intersecting_face_pairs, 0);
  EXPECT_EQ(mesh.vertices.size(), mesh.faces.size() / 2 + 2 + 1);  // a sphere with a hole
}

TEST(ScanRepair, TheCutOfAFinKeepsTheSphere) {
  Mesh mesh = test::finned_sphere();
  const double volume = signed_volume(shapes::sphere({1.0, 3}));
  ASSERT_TRUE(cut_out_non_manifold(mesh).complete);
  const SolidCheck check = check_solid(mesh);
  ASSERT_TRUE(check.usable()) << describe_problems(check);
  EXPECT_EQ(check.components[0].genus(), 0);
  EXPECT_NEAR(signed_volume(mesh), volume, 0.01 * volume);  // the faired patch follows the sphere
}

TEST(LoadSolid, ScanDefectsAreRepairedOnlyWhenAskedAndSaidSo) {
  const fs::path path = test::scratch_dir("mesh-load-scan") / "scan.obj";
  write_mesh(test::scan_with_defects(), path);
  const std::string refused = load_error(path);
  EXPECT_NE(refused.find("self-intersecting"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--repair-scan cuts out non-manifold spots"), std::string::npos)
      << refused;

  const LoadedMesh loaded = load_solid(path, {.repair_scan = true});
  EXPECT_TRUE(loaded.check.usable()) << describe_problems(loaded.check);
  EXPECT_EQ(loaded.check.components.size(), 1U);
  EXPECT_EQ(loaded.report.specks_removed, 1);
  EXPECT_EQ(loaded.report.speck_faces_removed, 12);
  EXPECT_EQ(loaded.report.self_intersections_removed, 10);
  const std::string text = format_text(mesh_info(loaded, "scan.obj", Unit::mm));
  EXPECT_NE(text.find("10 self-intersections removed by remeshing, 1 speck removed"),
            std::string::npos)
      << text;

  // Strict mode repairs nothing, and does not suggest it.
  const std::string strict = load_error(path, {.repair = RepairMode::strict, .repair_scan = true});
  EXPECT_EQ(strict.find("--repair-scan"), std::string::npos) << strict;
}

TEST(LoadSolid, NonManifoldSpotsWithinAPartAreCutOutOnlyWhenAsked) {
  const fs::path path = test::scratch_dir("mesh-load-fin") / "finned.obj";
  write_mesh(test::finned_sphere(), path);
  const std::string refused = load_error(path);
  EXPECT_NE(refused.find("1 non-manifold edge"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--repair-scan cuts out non-manifold spots"), std::string::npos)
      << refused;

  const LoadedMesh loaded = load_solid(path, {.repair_scan = true});
  EXPECT_TRUE(loaded.check.usable()) << describe_problems(loaded.check);
  EXPECT_EQ(loaded.report.non_manifold_cut, 1);
  EXPECT_GE(loaded.report.cut_faces_removed, 10);
  EXPECT_GT(loaded.report.cut_faces_added, 0);
  const std::string text = format_text(mesh_info(loaded, "finned.obj", Unit::mm));
  EXPECT_NE(text.find("1 non-manifold edge or vertex cut out"), std::string::npos) << text;
}

// Edges whose two faces turn by more than `degrees` against each other (a crumple folds them
// back).
int sharp_edges(const Mesh& mesh, double degrees) {
  std::map<std::pair<int, int>, std::vector<int>> faces_of_edge;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  const double cosine = std::cos(degrees * std::numbers::pi / 180.0);
  int sharp = 0;
  for (const auto& [edge, faces] : faces_of_edge) {
    if (faces.size() == 2 && face_normal(mesh, faces[0]).dot(face_normal(mesh, faces[1])) < cosine)
      ++sharp;
  }
  return sharp;
}

// The remeshed sphere is the same solid over as many triangles: closed, its vertices on the
// input's faces (between their least distance from the centre and the radius), its volume
// within 1 %; and the same mesh every time.
TEST(Remesh, KeepsTheSolidItRemeshes) {
  const Mesh ball = shapes::sphere({1.0, 3});
  const Mesh remeshed = remesh_isotropic(ball);
  EXPECT_TRUE(check_solid(remeshed).usable()) << describe_problems(check_solid(remeshed));
  EXPECT_GT(remeshed.faces.size(), ball.faces.size() / 2);
  EXPECT_LT(remeshed.faces.size(), 2 * ball.faces.size());
  for (const Vec3& v : remeshed.vertices) {
    EXPECT_GT(v.norm(), 0.98);
    EXPECT_LT(v.norm(), 1.0 + 1e-9);
  }
  EXPECT_NEAR(signed_volume(remeshed), signed_volume(ball), 0.01 * signed_volume(ball));
  const Mesh again = remesh_isotropic(ball);
  EXPECT_EQ(again.vertices, remeshed.vertices);
  EXPECT_EQ(again.faces, remeshed.faces);
}

// A decimated bumpy sphere folds faces back against their neighbours; remeshed, far fewer
// edges are that sharp, and the solid keeps its volume.
TEST(Remesh, SmoothsTheCrumplesOfADecimation) {
  const Mesh crumpled = test::decimated_bumpy_sphere();
  ASSERT_TRUE(check_solid(crumpled).usable());
  const Mesh remeshed = remesh_isotropic(crumpled);
  EXPECT_TRUE(check_solid(remeshed).usable());
  const int before = sharp_edges(crumpled, 90.0);
  EXPECT_GT(before, 10);
  EXPECT_LT(sharp_edges(remeshed, 90.0), before / 4);
  EXPECT_NEAR(signed_volume(remeshed), signed_volume(crumpled), 0.02 * signed_volume(crumpled));
}

TEST(Remesh, RejectsOptionsOutOfRange) {
  const Mesh ball = shapes::sphere({1.0, 1});
  EXPECT_THROW(remesh_isotropic(ball, {0.0, 3}), UsageError);
  EXPECT_THROW(remesh_isotropic(ball, {11.0, 3}), UsageError);
  EXPECT_THROW(remesh_isotropic(ball, {1.0, 0}), UsageError);
  EXPECT_THROW(remesh_isotropic(ball, {1.0, 21}), UsageError);
  EXPECT_NO_THROW(remesh_isotropic(ball, {10.0, 20}));
}

}  // namespace
}  // namespace hfb
