// hfblocks validate end to end: an output folder or block files in, a verdict and an exit
// code out (0 valid, 4 invalid, 3 unusable input, 2 usage).
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/mesh/io.hpp"

#include "support/box_union.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using nlohmann::json;
using test::box;
using test::run_cli;
using test::union_of_boxes;

struct BlockFile {
  Mesh mesh;
  std::string direction;
};

/// The mushroom of validate_test: a T milled from below and the cap's two side strips.
Mesh mushroom() {
  return union_of_boxes({box(1, 1, 0, 2, 2, 2), box(0, 0, 2, 3, 3, 3)});
}
std::vector<BlockFile> mushroom_blocks() {
  return {{union_of_boxes({box(1, 1, 0, 2, 2, 2), box(1, 0, 2, 2, 3, 3)}), "-z"},
          {union_of_boxes({box(0, 0, 2, 1, 3, 3)}), "+z"},
          {union_of_boxes({box(2, 0, 2, 3, 3, 3)}), "+z"}};
}

/// A folder with input.obj and out/ (decomposition.json and out/blocks/block-NN.obj).
/// `extra` is merged into the manifest's top level (unknown fields, a rotation...).
struct Folder {
  fs::path root;
  fs::path input;
  fs::path outdir;
  std::vector<fs::path> block_paths;
};

Folder write_folder(const std::string& name, const Mesh& solid,
                    const std::vector<BlockFile>& blocks, const json& extra = json::object(),
                    const std::string& extension = ".obj") {
  Folder folder;
  folder.root = test::scratch_dir("cli-validate-" + name);
  folder.input = folder.root / "input.obj";
  folder.outdir = folder.root / "out";
  write_mesh(solid, folder.input);
  fs::create_directories(folder.outdir / "blocks");
  json manifest = {{"format", "hfblocks-decomposition"},
                   {"version", 1},
                   {"input", folder.input.string()},
                   {"unit", "mm"},
                   {"blocks", json::array()}};
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string file = "blocks/block-0" + std::to_string(i) + extension;
    write_mesh(blocks[i].mesh, folder.outdir / file);
    folder.block_paths.push_back(folder.outdir / file);
    manifest["blocks"].push_back(
        {{"file", file}, {"direction", blocks[i].direction}, {"volume", 1.0}});
  }
  manifest.update(extra);
  test::write_file(folder.outdir / "decomposition.json", manifest.dump(2));
  return folder;
}

std::vector<std::string> block_args(const Folder& folder) {
  std::vector<std::string> args = {"validate", folder.input.string(), "--blocks"};
  for (const fs::path& p : folder.block_paths) args.push_back(p.string());
  return args;
}

std::set<std::string> failure_kinds(const std::string& json_text) {
  const json report = json::parse(json_text);
  std::set<std::string> kinds;
  for (const json& f : report["failures"]) kinds.insert(f["kind"].get<std::string>());
  return kinds;
}

TEST(CliValidate, ValidFolderExitsZero) {
  const Folder folder = write_folder("valid", mushroom(), mushroom_blocks());
  const auto text = run_cli({"validate", folder.input.string(), folder.outdir.string()});
  EXPECT_EQ(text.exit_code, 0) << text.out << text.err;
  EXPECT_NE(text.out.find("verdict: VALID"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("blocks/block-00.obj"), std::string::npos) << text.out;

  const auto machine =
      run_cli({"validate", folder.input.string(), folder.outdir.string(), "--json"});
  EXPECT_EQ(machine.exit_code, 0) << machine.err;
  const json report = json::parse(machine.out);
  EXPECT_TRUE(report["valid"].get<bool>());
  EXPECT_EQ(report["block_count"], 3);
  EXPECT_EQ(report["blocks"][0]["direction"], "-z");
  EXPECT_FALSE(report["blocks"][0]["direction_inferred"].get<bool>());
}

TEST(CliValidate, WrongDirectionExitsFour) {
  std::vector<BlockFile> blocks = mushroom_blocks();
  blocks[0].direction = "+z";  // the T upside down
  const Folder folder = write_folder("upside-down", mushroom(), blocks);
  const auto result =
      run_cli({"validate", folder.input.string(), folder.outdir.string(), "--json"});
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_EQ(failure_kinds(result.out), std::set<std::string>{"not_height_field"}) << result.out;
  const auto text = run_cli({"validate", folder.input.string(), folder.outdir.string()});
  EXPECT_EQ(text.exit_code, 4);
  EXPECT_NE(text.out.find("verdict: INVALID"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("not a height field along +z"), std::string::npos) << text.out;
}

TEST(CliValidate, OverlapGapAndOutsideExitFour) {
  std::vector<BlockFile> overlap = mushroom_blocks();
  overlap[2].mesh = union_of_boxes({box(1.5, 0, 2, 3, 3, 3)});
  std::vector<BlockFile> gap = mushroom_blocks();
  gap[2].mesh = union_of_boxes({box(2, 0, 2.2, 3, 3, 3)});
  std::vector<BlockFile> outside = mushroom_blocks();
  outside.push_back({union_of_boxes({box(5, 5, 5, 6, 6, 6)}), "+z"});
  const std::vector<std::pair<std::vector<BlockFile>, std::string>> cases = {
      {overlap, "overlap"}, {gap, "uncovered"}, {outside, "outside_solid"}};
  for (const auto& [blocks, kind] : cases) {
    const Folder folder = write_folder(kind, mushroom(), blocks);
    const auto result =
        run_cli({"validate", folder.input.string(), folder.outdir.string(), "--json"});
    EXPECT_EQ(result.exit_code, 4) << kind << result.err;
    EXPECT_EQ(failure_kinds(result.out), std::set<std::string>{kind}) << result.out;
  }
}

TEST(CliValidate, BlockFilesWithInferredOrGivenDirections) {
  const Folder folder = write_folder("block-files", mushroom(), mushroom_blocks());
  const auto inferred = run_cli(block_args(folder));
  EXPECT_EQ(inferred.exit_code, 0) << inferred.out << inferred.err;
  // The T is an extrusion along x: +x has the largest base. Inferred directions are marked.
  EXPECT_NE(inferred.out.find("+x?"), std::string::npos) << inferred.out;

  std::vector<std::string> given = block_args(folder);
  given.push_back("--dirs=-z,auto,+z");
  const auto right = run_cli(given);
  EXPECT_EQ(right.exit_code, 0) << right.out << right.err;

  std::vector<std::string> wrong = block_args(folder);
  wrong.push_back("--dirs");
  wrong.push_back("+z,+z,+z");
  wrong.push_back("--json");
  const auto result = run_cli(wrong);
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_EQ(failure_kinds(result.out), std::set<std::string>{"not_height_field"});
}

TEST(CliValidate, SoupBlocksAreRead) {
  const Folder folder = write_folder("stl", mushroom(), mushroom_blocks(), json::object(), ".stl");
  const auto result = run_cli({"validate", folder.input.string(), folder.outdir.string()});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
}

TEST(CliValidate, RotationFromTheManifest) {
  const Eigen::Matrix3d to_milling =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  std::vector<BlockFile> blocks = mushroom_blocks();
  for (BlockFile& b : blocks) b.mesh = test::transformed(b.mesh, to_milling.transpose());
  const Mesh solid = test::transformed(mushroom(), to_milling.transpose());
  json rows = json::array();
  for (int i = 0; i < 3; ++i)
    rows.push_back({to_milling(i, 0), to_milling(i, 1), to_milling(i, 2)});
  const Folder rotated = write_folder("rotated", solid, blocks, {{"rotation", rows}});
  const auto with_rotation = run_cli({"validate", rotated.input.string(), rotated.outdir.string()});
  EXPECT_EQ(with_rotation.exit_code, 0) << with_rotation.out << with_rotation.err;

  const Folder unrotated = write_folder("unrotated", solid, blocks);
  const auto without =
      run_cli({"validate", unrotated.input.string(), unrotated.outdir.string(), "--json"});
  EXPECT_EQ(without.exit_code, 4) << without.err;
  EXPECT_TRUE(failure_kinds(without.out).count("not_height_field")) << without.out;
}

TEST(CliValidate, AngleToleranceOption) {
  // A block whose top has a small wall overhanging by 1 degree.
  Mesh step = union_of_boxes({box(0, 0, 0, 10, 10, 5), box(5, 0, 5, 10, 10, 5.1)});
  for (Vec3& p : step.vertices) {
    if (p.x() == 5.0 && p.z() == 5.1) p.x() -= 0.1 * std::tan(std::numbers::pi / 180.0);
  }
  const Folder folder = write_folder("angle", step, {{step, "+z"}});
  EXPECT_EQ(run_cli({"validate", folder.input.string(), folder.outdir.string()}).exit_code, 4);
  const auto tolerated = run_cli(
      {"validate", folder.input.string(), folder.outdir.string(), "--angle-tolerance", "2"});
  EXPECT_EQ(tolerated.exit_code, 0) << tolerated.out << tolerated.err;
  EXPECT_EQ(run_cli({"validate", folder.input.string(), folder.outdir.string(), "--angle-tolerance",
                     "90"})
                .exit_code,
            2);
}

TEST(CliValidate, UnitComesFromTheManifestUnlessGiven) {
  const Folder folder = write_folder("unit", mushroom(), mushroom_blocks(), {{"unit", "cm"}});
  const auto from_manifest = run_cli({"validate", folder.input.string(), folder.outdir.string()});
  EXPECT_EQ(from_manifest.exit_code, 0) << from_manifest.err;
  EXPECT_NE(from_manifest.out.find("cm^3"), std::string::npos) << from_manifest.out;
  const auto given =
      run_cli({"validate", folder.input.string(), folder.outdir.string(), "--unit", "in"});
  EXPECT_NE(given.out.find("in^3"), std::string::npos) << given.out;
}

TEST(CliValidate, UnusableInputsExitThree) {
  const Folder folder = write_folder("unusable", mushroom(), mushroom_blocks());
  Mesh open = mushroom();
  open.faces.pop_back();
  write_mesh(open, folder.root / "open.obj");
  const auto open_input =
      run_cli({"validate", (folder.root / "open.obj").string(), folder.outdir.string()});
  EXPECT_EQ(open_input.exit_code, 3);
  EXPECT_NE(open_input.err.find("open.obj"), std::string::npos) << open_input.err;

  const auto no_folder =
      run_cli({"validate", folder.input.string(), (folder.root / "nothing").string()});
  EXPECT_EQ(no_folder.exit_code, 3);
  EXPECT_NE(no_folder.err.find("decomposition.json"), std::string::npos) << no_folder.err;

  const auto missing_block =
      run_cli({"validate", folder.input.string(), "--blocks", (folder.root / "x.obj").string()});
  EXPECT_EQ(missing_block.exit_code, 3);
  EXPECT_NE(missing_block.err.find("x.obj"), std::string::npos) << missing_block.err;
}

TEST(CliValidate, MalformedManifestFieldsAreNamed) {
  const std::vector<std::pair<json, std::string>> cases = {
      {{{"format", "something-else"}}, "\"format\""},
      {{{"version", 2}}, "\"version\""},
      {{{"unit", "furlong"}}, "\"unit\""},
      {{{"rotation", {{1, 0, 0}, {0, 1, 0}}}}, "\"rotation\""},
      {{{"rotation", {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}}}}, "\"rotation\""},
      {{{"blocks", {{{"file", "blocks/block-00.obj"}, {"direction", "up"}}}}},
       "\"blocks[0].direction\""},
      {{{"blocks", {{{"direction", "+z"}}}}}, "\"blocks[0].file\""},
      {{{"blocks", {{{"file", "blocks/block-00.obj"}, {"direction", "+z"}, {"base", "low"}}}}},
       "\"blocks[0].base\""},
      {{{"blocks", "all"}}, "\"blocks\""}};
  for (const auto& [extra, field] : cases) {
    const Folder folder = write_folder("malformed", mushroom(), mushroom_blocks(), extra);
    const auto result = run_cli({"validate", folder.input.string(), folder.outdir.string()});
    EXPECT_EQ(result.exit_code, 3) << extra.dump() << result.out;
    EXPECT_NE(result.err.find(field), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("decomposition.json"), std::string::npos) << result.err;
  }
  Folder missing = write_folder("missing-field", mushroom(), mushroom_blocks());
  json manifest = json::parse(test::read_file(missing.outdir / "decomposition.json"));
  manifest.erase("input");
  test::write_file(missing.outdir / "decomposition.json", manifest.dump());
  const auto result = run_cli({"validate", missing.input.string(), missing.outdir.string()});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.err.find("\"input\" is missing"), std::string::npos) << result.err;
  test::write_file(missing.outdir / "decomposition.json", "{ not json");
  EXPECT_EQ(run_cli({"validate", missing.input.string(), missing.outdir.string()}).exit_code, 3);
}

TEST(CliValidate, DeclaredBaseIsChecked) {
  const Folder folder = write_folder("base", mushroom(), mushroom_blocks());
  json manifest = json::parse(test::read_file(folder.outdir / "decomposition.json"));
  manifest["blocks"][0]["base"] = 3.0;  // the T's top, right for -z
  test::write_file(folder.outdir / "decomposition.json", manifest.dump());
  EXPECT_EQ(run_cli({"validate", folder.input.string(), folder.outdir.string()}).exit_code, 0);
  manifest["blocks"][0]["base"] = 2.5;
  test::write_file(folder.outdir / "decomposition.json", manifest.dump());
  const auto result =
      run_cli({"validate", folder.input.string(), folder.outdir.string(), "--json"});
  EXPECT_EQ(result.exit_code, 4);
  EXPECT_TRUE(failure_kinds(result.out).count("below_base")) << result.out;
}

TEST(CliValidate, UsageErrorsExitTwo) {
  const Folder folder = write_folder("usage", mushroom(), mushroom_blocks());
  std::vector<std::string> both = block_args(folder);
  both.insert(both.begin() + 2, folder.outdir.string());
  EXPECT_EQ(run_cli(both).exit_code, 2);
  EXPECT_EQ(run_cli({"validate", folder.input.string()}).exit_code, 2);
  std::vector<std::string> miscounted = block_args(folder);
  miscounted.push_back("--dirs=+z,+z");
  const auto result = run_cli(miscounted);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--dirs"), std::string::npos) << result.err;
  EXPECT_EQ(
      run_cli({"validate", folder.input.string(), folder.outdir.string(), "--dirs=+z"}).exit_code,
      2);
}

}  // namespace
}  // namespace hfb
