// hfblocks info end to end: valid meshes print their figures, harmless defects are fixed and
// reported, unusable or hostile files exit 3 with a message naming the file.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/mesh/io.hpp"

#include "support/meshes.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using test::combined;
using test::cube;
using test::inverted;

fs::path write_mesh_file(const std::string& name, const Mesh& mesh) {
  fs::path path = test::scratch_dir("cli-info-" + name) / name;
  write_mesh(mesh, path);
  return path;
}

fs::path write_text_file(const std::string& name, const std::string& content) {
  fs::path path = test::scratch_dir("cli-info-" + name) / name;
  test::write_file(path, content);
  return path;
}

template <class T>
void append_raw(std::string& out, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out.append(raw, sizeof(T));
}

TEST(CliInfo, PrintsTheFiguresOfAValidMesh) {
  const fs::path path = write_mesh_file("cube.obj", cube(Vec3::Zero(), 2));
  const test::CliResult result = test::run_cli({"info", path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("12 triangles"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("1 (genus 0)"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("closed 2-manifold, outward oriented, no self-intersections"),
            std::string::npos);
  EXPECT_NE(result.out.find("2 x 2 x 2 mm"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("8 mm^3"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("nothing"), std::string::npos) << result.out;
  EXPECT_TRUE(result.err.empty()) << result.err;
}

TEST(CliInfo, PartsThatPassThroughEachOtherAreUnitedAndSaidSo) {
  const fs::path path =
      write_mesh_file("overlapping.obj", combined(cube(), cube(Vec3(0.5, 0.5, 0.5))));
  const test::CliResult text = test::run_cli({"info", path.string()});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("2 touching or intersecting parts united"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("1.875 mm^3"), std::string::npos) << text.out;
  const test::CliResult json = test::run_cli({"info", "--json", path.string()});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["fixed"]["parts_united"], 2) << json.out;
}

// `info PATH` exits 3 with `hint` in its message; with `flag` it succeeds: its JSON output.
nlohmann::json info_only_with(const fs::path& path, const std::string& flag,
                              const std::string& hint) {
  const test::CliResult refused = test::run_cli({"info", path.string()});
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find(hint), std::string::npos) << refused.err;
  const test::CliResult json = test::run_cli({"info", "--json", flag, path.string()});
  EXPECT_EQ(json.exit_code, 0) << json.err;
  return json.exit_code == 0 ? nlohmann::json::parse(json.out) : nlohmann::json{};
}

TEST(CliInfo, HolesAreClosedWithFillHolesAndCounted) {
  Mesh open = cube();
  open.faces.resize(10);
  const nlohmann::json info = info_only_with(write_mesh_file("open.off", open), "--fill-holes",
                                             "(--fill-holes closes holes");
  ASSERT_FALSE(info.is_null());
  EXPECT_EQ(info["fixed"]["holes_filled"], 1) << info;
  EXPECT_EQ(info["fixed"]["hole_faces_added"], 2) << info;
  EXPECT_DOUBLE_EQ(info["volume"].get<double>(), 1.0) << info;
}

TEST(CliInfo, ScanDefectsAreRepairedWithRepairScanAndCounted) {
  const nlohmann::json info =
      info_only_with(write_mesh_file("scan.obj", test::scan_with_defects()), "--repair-scan",
                     "remeshes a part that passes through itself");
  ASSERT_FALSE(info.is_null());
  EXPECT_EQ(info["fixed"]["specks_removed"], 1) << info;
  EXPECT_EQ(info["fixed"]["speck_faces_removed"], 12) << info;
  EXPECT_EQ(info["fixed"]["self_intersections_removed"], 10) << info;
  EXPECT_EQ(info["components"].size(), 1U) << info;
}

TEST(CliInfo, JsonAndUnits) {
  const fs::path path = write_mesh_file("cube.ply", cube());
  const test::CliResult result = test::run_cli({"info", path.string(), "--unit", "in", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["faces"], 12);
  EXPECT_EQ(json["vertices"], 8);
  EXPECT_EQ(json["unit"], "in");
  EXPECT_DOUBLE_EQ(json["size_mm"][2].get<double>(), 25.4);
  EXPECT_DOUBLE_EQ(json["volume"].get<double>(), 1.0);
  EXPECT_EQ(json["components"].size(), 1U);

  const test::CliResult text = test::run_cli({"info", path.string(), "--unit", "in"});
  EXPECT_NE(text.out.find("1 x 1 x 1 in = 25.4 x 25.4 x 25.4 mm"), std::string::npos) << text.out;
}

TEST(CliInfo, UsageErrorsExit2) {
  EXPECT_EQ(test::run_cli({"info"}).exit_code, 2);
  const fs::path path = write_mesh_file("cube.off", cube());
  EXPECT_EQ(test::run_cli({"info", path.string(), "--unit", "furlong"}).exit_code, 2);
  const test::CliResult help = test::run_cli({"info", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--unit"), std::string::npos);
  EXPECT_NE(help.out.find("=mm"), std::string::npos) << help.out;
}

struct Harmless {
  std::string name;
  Mesh mesh;
  std::string fixed;
};

void PrintTo(const Harmless& h, std::ostream* out) {
  *out << h.name;
}

Mesh with_unreferenced_and_degenerate() {
  Mesh mesh = cube();
  mesh.vertices.emplace_back(5, 5, 5);
  mesh.faces.push_back({0, 0, 3});
  return mesh;
}

class CliInfoFixes : public ::testing::TestWithParam<Harmless> {};

TEST_P(CliInfoFixes, HarmlessDefectsAreFixedAndReported) {
  const fs::path path = write_mesh_file(GetParam().name, GetParam().mesh);
  const test::CliResult result = test::run_cli({"info", path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find(GetParam().fixed), std::string::npos) << result.out;
}

INSTANTIATE_TEST_SUITE_P(
    Meshes, CliInfoFixes,
    ::testing::Values(Harmless{"inverted.obj", inverted(cube()), "1 inward component flipped"},
                      Harmless{"soup.stl", cube(), "28 duplicate vertices merged"},
                      Harmless{"degenerate.off", with_unreferenced_and_degenerate(),
                               "1 unreferenced vertex removed, 1 degenerate face removed"}));

struct Unusable {
  std::string name;
  std::string content;
  std::string message;
};

void PrintTo(const Unusable& u, std::ostream* out) {
  *out << u.name;
}

std::string obj_text(const Mesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  for (const Vec3& p : mesh.vertices) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Triangle& t : mesh.faces)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return out.str();
}

Mesh open_cube() {
  Mesh mesh = cube();
  mesh.faces.pop_back();
  return mesh;
}

Mesh folded_cube() {
  Mesh mesh = cube();
  mesh.vertices[7] = Vec3(0.4, 0.3, -0.5);
  return mesh;
}

std::string binary_stl_claiming(std::uint32_t triangles) {
  std::string bytes(80, ' ');
  append_raw(bytes, triangles);
  return bytes + std::string(100, '\0');
}

std::string junk() {
  std::string bytes;
  std::uint32_t state = 12345;
  for (int i = 0; i < 5000; ++i) {
    state = state * 1664525U + 1013904223U;
    bytes += static_cast<char>(state >> 24);
  }
  return bytes;
}

class CliInfoRejects : public ::testing::TestWithParam<Unusable> {};

TEST_P(CliInfoRejects, UnusableInputExits3NamingTheFile) {
  const fs::path path = write_text_file(GetParam().name, GetParam().content);
  const auto start = std::chrono::steady_clock::now();
  const test::CliResult result = test::run_cli({"info", path.string()});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.exit_code, 3) << result.out << result.err;
  EXPECT_NE(result.err.find("hfblocks: error: " + path.string() + ": "), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find(GetParam().message), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_LT(seconds, 10.0) << "hostile input must fail fast";
}

INSTANTIATE_TEST_SUITE_P(
    Files, CliInfoRejects,
    ::testing::Values(
        Unusable{"empty.obj", "", "the file is empty"},
        Unusable{"junk.stl", junk(), "binary STL header declares"},
        Unusable{"junk.ply", junk(), "not a valid PLY file"},
        Unusable{"nan.obj",
                 "v 0 0 0\nv 1 nan 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
                 "1 vertex has non-finite coordinates"},
        Unusable{"open.obj", obj_text(open_cube()), "not a closed 2-manifold: 3 boundary edges"},
        Unusable{"edge.obj", obj_text(combined(cube(), cube(Vec3(1, 1, 0)))),
                 "1 non-manifold edge"},
        Unusable{"folded.obj", obj_text(folded_cube()), "self-intersecting"},
        // Parts that pass through each other are united, unless one also crosses itself.
        Unusable{"crossing.obj", obj_text(combined(folded_cube(), cube(Vec3(0.5, 0.5, 0.5)))),
                 "components 1 and 2 intersect each other"},
        Unusable{"nested.obj", obj_text(combined(cube(Vec3::Zero(), 3), cube(Vec3(1, 1, 1)))),
                 "component 2 lies inside another component but faces outward"},
        Unusable{"huge.stl", binary_stl_claiming(1U << 31), "declares 2147483648 triangles"},
        Unusable{
            "huge.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
            "vertex_indices\n"
            "end_header\n" +
                std::string(64, '\0'),
            "declares 2147483648 vertex elements"},
        Unusable{"huge.off", "OFF\n4 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n",
                 "face 1 of 2000000000"},
        Unusable{"cube.3ds", "whatever", "unknown mesh format '.3ds'"}));

TEST(CliInfo, MissingFileExits3) {
  const fs::path path = test::scratch_dir("cli-info-missing") / "absent.stl";
  const test::CliResult result = test::run_cli({"info", path.string()});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.err.find(path.string() + ": no such file"), std::string::npos) << result.err;
}

TEST(CliInfo, SharedModels) {
  const auto models = test::shared_models_dir();
  if (!models) GTEST_SKIP() << "shared models folder not found (set HFB_MODELS_DIR)";
  // Face counts from the models' README.
  const std::vector<std::pair<std::string, int>> expected = {
      {"airplane.obj", 10796},    {"cube-spike.obj", 34752}, {"egea.obj", 30000},
      {"egea-smooth.obj", 30000}, {"maxplank.obj", 54000},   {"maxplank-smooth.obj", 54000},
      {"moai.obj", 39996}};
  for (const auto& [name, faces] : expected) {
    const fs::path path = *models / name;
    if (!fs::exists(path)) {
      ADD_FAILURE() << path << " is missing from the shared models";
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const test::CliResult result = test::run_cli({"info", path.string(), "--json"});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(result.exit_code, 0) << name << ": " << result.err;
    const nlohmann::json json = nlohmann::json::parse(result.out);
    EXPECT_EQ(json["faces"], faces) << name;
    EXPECT_EQ(json["components"].size(), 1U) << name;
    EXPECT_EQ(json["components"][0]["genus"], 0) << name;
    EXPECT_GT(json["volume"].get<double>(), 0.0) << name;
    EXPECT_EQ(json["fixed"]["unreferenced_vertices_removed"], name == "airplane.obj" ? 1617 : 0)
        << name;
    EXPECT_LT(seconds, 3.0) << name << " took " << seconds
                            << " s (measured 0.12-0.45 s in Release on a busy machine)";
  }
}

}  // namespace
}  // namespace hfb
