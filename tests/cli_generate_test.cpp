// hfblocks generate: writes the shapes that the library builds, exactly, and nothing at all
// when the command line is wrong.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hfb/mesh/io.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using test::run_cli;

// The mesh as written, read back with the project's reader.
Mesh read_back(const fs::path& path) {
  const PolygonSoup soup = read_polygon_soup(path);
  Mesh mesh;
  mesh.vertices = soup.points;
  for (const auto& polygon : soup.polygons)
    mesh.faces.push_back({polygon[0], polygon[1], polygon[2]});
  return mesh;
}

int entries_in(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(CliGenerate, ListsShapesAndParameters) {
  const auto result = run_cli({"generate", "--list"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  for (const char* name : {"box:", "l-shape:", "stairs:", "mushroom:", "holed-slab:", "hollow-box:",
                           "spiky-cube:", "sphere:", "hollow-sphere:", "torus:", "blob:"}) {
    EXPECT_NE(result.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(result.out.find("spike_height (default 1)"), std::string::npos) << result.out;
}

TEST(CliGenerate, WritesTheLibraryMeshExactly) {
  const fs::path dir = test::scratch_dir("cli-generate-exact");
  const fs::path output = dir / "sub" / "torus.obj";
  const auto result = run_cli({"generate", "torus", "-p", "minor_radius=0.2", "--param",
                               "major_segments=12", "-o", output.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("384 faces"), std::string::npos) << result.out;
  const Mesh expected = shapes::torus({.minor_radius = 0.2, .major_segments = 12});
  for (const char* format : {"torus.obj", "torus.off", "torus.ply"}) {
    const fs::path file = dir / "sub" / format;
    if (file != output) {
      ASSERT_EQ(run_cli({"generate", "torus", "-p", "minor_radius=0.2", "-p", "major_segments=12",
                         "-o", file.string()})
                    .exit_code,
                0);
    }
    const Mesh written = read_back(file);
    EXPECT_EQ(written.vertices, expected.vertices) << format;  // exact text and binary doubles
    EXPECT_EQ(written.faces, expected.faces) << format;
  }
  EXPECT_EQ(entries_in(dir / "sub"), 3) << "a temporary file was left behind";
}

// CGAL's default random generator is seeded with the time in seconds: the two runs are made
// in different seconds so that any use of it would show.
TEST(CliGenerate, BlobIsTheSameInEveryProcess) {
  const fs::path dir = test::scratch_dir("cli-generate-blob");
  std::time_t previous = 0;
  for (const char* name : {"a.obj", "b.obj"}) {
    while (std::time(nullptr) == previous)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    previous = std::time(nullptr);
    const auto result =
        run_cli({"generate", "blob", "-p", "resolution=10", "-o", (dir / name).string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  const std::string a = test::read_file(dir / "a.obj");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, test::read_file(dir / "b.obj"));
}

TEST(CliGenerate, BadCommandLinesAreUsageErrorsAndWriteNothing) {
  const fs::path dir = test::scratch_dir("cli-generate-usage");
  const std::string output = (dir / "out.obj").string();
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"generate", "cube", "-o", output}, "valid shapes: box, l-shape"},
      {{"generate", "box", "-p", "colour=red", "-o", output}, "valid parameters: size_x"},
      {{"generate", "box", "-p", "resolution", "-o", output}, "not of the form key=value"},
      {{"generate", "box", "-p", "resolution=2", "-p", "resolution=3", "-o", output},
       "given twice"},
      {{"generate", "box", "-p", "size_x=-1", "-o", output}, "size_x = -1 is out of range"},
      {{"generate", "box", "-p", "resolution=many", "-o", output}, "is not an integer"},
      {{"generate", "box"}, "-o"},
      {{"generate", "-o", output}, "name a shape"},
      {{"generate", "box", "-o", (dir / "out.xyz").string()}, ".xyz"},
  };
  for (const auto& c : cases) {
    const auto result = run_cli(c.args);
    EXPECT_EQ(result.exit_code, 2) << c.message;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << result.err;
  }
  EXPECT_EQ(entries_in(dir), 0);
}

TEST(CliGenerate, AFailedRunKeepsThePreviousFile) {
  const fs::path dir = test::scratch_dir("cli-generate-keep");
  const fs::path output = dir / "shape.obj";
  test::write_file(output, "previous\n");
  const auto result =
      run_cli({"generate", "sphere", "-p", "subdivisions=99", "-o", output.string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(test::read_file(output), "previous\n");
  EXPECT_EQ(entries_in(dir), 1);
}

}  // namespace
}  // namespace hfb
