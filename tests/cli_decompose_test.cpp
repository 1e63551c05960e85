// hfblocks decompose end to end: generated shapes and the shared models are decomposed by the
// CLI, and every result is re-checked by a separate `hfblocks validate` run.
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/mesh/io.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/meshes.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace hfb {
namespace {

using test::run_cli;

json read_json(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Generates a built-in shape into `dir` and returns its path.
fs::path generate(const std::string& shape, const fs::path& dir) {
  fs::path file = dir / (shape + ".obj");
  const auto result = run_cli({"generate", shape, "-o", file.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return file;
}

// Decomposes `input` into `outdir`, expects success, and checks the folder is what
// decomposition.json says and that an independent `hfblocks validate` accepts it.
json decompose_and_validate(const fs::path& input, const fs::path& outdir,
                            const std::vector<std::string>& options,
                            const std::vector<std::string>& validate_options = {}) {
  std::vector<std::string> args = {"decompose", input.string(), "-o", outdir.string(), "-q"};
  args.insert(args.end(), options.begin(), options.end());
  const auto result = run_cli(args);
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  if (result.exit_code != 0) return {};
  json manifest = read_json(outdir / "decomposition.json");
  EXPECT_TRUE(manifest["validation"]["valid"].get<bool>());
  const json& blocks = manifest["blocks"];
  EXPECT_GE(blocks.size(), 1u);
  EXPECT_EQ(manifest["figures"]["blocks"], blocks.size());
  int files = 0;
  for (const auto& entry : fs::directory_iterator(outdir / "blocks"))
    files += entry.is_regular_file();
  EXPECT_EQ(files, static_cast<int>(blocks.size()));
  for (const json& b : blocks) EXPECT_TRUE(fs::exists(outdir / b["file"].get<std::string>()));

  std::vector<std::string> validate = {"validate", input.string(), outdir.string(), "--json"};
  validate.insert(validate.end(), validate_options.begin(), validate_options.end());
  const auto check = run_cli(validate);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const json report = json::parse(check.out);
  EXPECT_TRUE(report["valid"].get<bool>());
  EXPECT_EQ(report["block_count"], blocks.size());
  EXPECT_DOUBLE_EQ(report["coverage"]["uncovered_fraction"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(report["containment"]["outside_fraction"].get<double>(), 0.0);
  return manifest;
}

class GeneratedShape : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneratedShape, DecomposesIntoValidBlocks) {
  const fs::path dir = test::scratch_dir("cli_decompose_" + GetParam());
  const fs::path input = generate(GetParam(), dir);
  decompose_and_validate(input, dir / "out", {"--orientation", "none"});
}

INSTANTIATE_TEST_SUITE_P(Shapes, GeneratedShape,
                         ::testing::Values("box", "l-shape", "stairs", "holed-slab", "hollow-box",
                                           "sphere", "hollow-sphere", "torus", "mushroom",
                                           "spiky-cube", "blob"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::erase(name, '-');
                           return name;
                         });

TEST(CliDecompose, SingleHeightFieldsStayOneBlock) {
  const fs::path dir = test::scratch_dir("cli_decompose_single");
  for (const std::string shape : {"box", "stairs"}) {
    const json manifest =
        decompose_and_validate(generate(shape, dir), dir / shape, {"--orientation", "none"});
    EXPECT_EQ(manifest["figures"]["blocks"], 1) << shape;
  }
}

// Three spheres stacked into each other as separate shells: decomposed as their union, which
// the warning names; the validator, reading the same file, checks the blocks against it.
TEST(CliDecompose, PartsThatPassThroughEachOtherAreDecomposedAsTheirUnion) {
  const fs::path dir = test::scratch_dir("cli_decompose_united");
  const fs::path input = dir / "snowman.obj";
  write_mesh(test::stacked_spheres(), input);
  const json manifest = decompose_and_validate(input, dir / "out", {"--candidate-sets", "2"});
  EXPECT_LE(manifest["figures"]["blocks"].get<int>(), 8);
  EXPECT_EQ(manifest["input_repairs"]["parts_united"], 3) << manifest["input_repairs"];
  const auto result = run_cli(
      {"decompose", input.string(), "-o", (dir / "again").string(), "-q", "--candidate-sets", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("warning: 3 closed parts of the input touch or pass through each "
                            "other: they were replaced by their exact union"),
            std::string::npos)
      << result.err;
}

// A ball of voxels, each a cube of its own that shares its corners with its neighbours, the
// sides split along one diagonal or the other by the parity of x: the walls between cubes of
// one x layer cancel, the layers (touching face to face on other triangles) are united.
TEST(CliDecompose, AModelOfTouchingVoxelsIsDecomposedAsOneSolid) {
  const fs::path dir = test::scratch_dir("cli_decompose_voxels");
  Mesh voxels;
  int cells = 0;
  for (int x = -3; x < 3; ++x) {
    for (int y = -3; y < 3; ++y) {
      for (int z = -3; z < 3; ++z) {
        const Vec3 lo(x, y, z);
        if ((lo + Vec3::Constant(0.5)).norm() > 2.4) continue;
        ++cells;
        voxels = test::combined(
            std::move(voxels),
            x % 2 == 0 ? test::cube(lo) : test::box_mesh_other_diagonals(lo, lo + Vec3::Ones()));
      }
    }
  }
  const fs::path input = dir / "voxels.obj";
  write_mesh(voxels, input);
  const json manifest = decompose_and_validate(input, dir / "out", {});
  EXPECT_GT(manifest["input_repairs"]["opposite_faces_removed"].get<int>(), 0);
  EXPECT_GT(manifest["input_repairs"]["parts_united"].get<int>(), 1);
  double volume = 0.0;
  for (const json& block : manifest["blocks"]) volume += block["volume"].get<double>();
  EXPECT_NEAR(volume, cells, 1e-9 * cells);
  EXPECT_LE(manifest["figures"]["blocks"].get<int>(), 6);
}

// A ball open at the bottom, as a scan often is: refused unless --fill-holes, which closes it
// and says so; the validator reads the input the same way.
// INPUT, which has a defect `flag` repairs (a load option that changes the solid), is refused
// naming the flag, decomposed into valid blocks with it (validated with it too) and a warning
// starting with `warning`, and refused by validate without it; `flag` excludes --smooth-mesh.
// Returns the manifest.
json expect_decomposed_only_with(const fs::path& input, const std::string& flag,
                                 const std::string& warning) {
  const fs::path dir = input.parent_path();
  const auto refused = run_cli({"decompose", input.string(), "-o", (dir / "no").string(), "-q"});
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find(flag), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "no"));
  const json manifest = decompose_and_validate(input, dir / "out", {flag}, {flag});
  const auto again =
      run_cli({"decompose", input.string(), "-o", (dir / "again").string(), "-q", flag});
  EXPECT_NE(again.err.find("warning: " + warning), std::string::npos) << again.err;
  const auto unrepaired = run_cli({"validate", input.string(), (dir / "out").string()});
  EXPECT_EQ(unrepaired.exit_code, 3) << unrepaired.err;
  const auto excluded = run_cli({"decompose", input.string(), "-o", (dir / "x").string(), flag,
                                 "--smooth-mesh", input.string()});
  EXPECT_EQ(excluded.exit_code, 2) << excluded.err;
  return manifest;
}

TEST(CliDecompose, AnOpenModelIsDecomposedOnlyWithFillHoles) {
  Mesh ball = shapes::sphere({10.0, 3});
  std::erase_if(ball.faces, [&](const Triangle& t) {
    return ball.vertices[t[0]].z() + ball.vertices[t[1]].z() + ball.vertices[t[2]].z() < -18.0;
  });
  const fs::path input = test::scratch_dir("cli_decompose_holes") / "open-ball.stl";
  write_mesh(ball, input);
  const json manifest =
      expect_decomposed_only_with(input, "--fill-holes", "1 hole(s) of the input were closed by");
  EXPECT_EQ(manifest["input_repairs"]["holes_filled"], 1) << manifest["input_repairs"];
  EXPECT_GT(manifest["input_repairs"]["hole_faces_added"].get<int>(), 10);
}

TEST(CliDecompose, AScanWithDefectsIsDecomposedOnlyWithRepairScan) {
  const fs::path input = test::scratch_dir("cli_decompose_scan") / "scan.obj";
  write_mesh(test::scan_with_defects(), input);
  const json manifest = expect_decomposed_only_with(
      input, "--repair-scan",
      "1 speck(s) of the input (12 faces) removed, 10 self-intersection(s) remeshed apart");
  EXPECT_EQ(manifest["input_repairs"]["specks_removed"], 1) << manifest["input_repairs"];
  EXPECT_EQ(manifest["input_repairs"]["self_intersections_removed"], 10);
}

TEST(CliDecompose, ADecimatedScanWithAFinIsDecomposedOnlyWithRepairScan) {
  const fs::path input = test::scratch_dir("cli_decompose_fin") / "finned.stl";
  write_mesh(test::finned_sphere(), input);
  const json manifest = expect_decomposed_only_with(
      input, "--repair-scan", "1 non-manifold edge(s) and vertices cut out of the input");
  EXPECT_EQ(manifest["input_repairs"]["non_manifold_cut"], 1) << manifest["input_repairs"];
  EXPECT_GT(manifest["input_repairs"]["cut_faces_added"].get<int>(), 0);
}

TEST(CliDecompose, ResultDoesNotDependOnTheThreadCount) {
  const fs::path dir = test::scratch_dir("cli_decompose_threads");
  for (const std::string shape : {"torus", "spiky-cube"}) {  // the cube merges blocks
    const fs::path input = generate(shape, dir);
    decompose_and_validate(input, dir / shape / "one", {"--orientation", "none", "--threads", "1"});
    decompose_and_validate(input, dir / shape / "two", {"--orientation", "none", "--threads", "2"});
    const json one = read_json(dir / shape / "one" / "decomposition.json");
    const json two = read_json(dir / shape / "two" / "decomposition.json");
    EXPECT_EQ(one["blocks"], two["blocks"]) << shape;
    for (const json& b : one["blocks"]) {
      const std::string file = b["file"].get<std::string>();
      EXPECT_EQ(test::read_file(dir / shape / "one" / file),
                test::read_file(dir / shape / "two" / file))
          << shape << " " << file;
    }
  }
}

TEST(CliDecompose, TouchingBlocksWhoseUnionIsABlockAreMerged) {
  // The spiky cube's resolution leaves two blocks milled along +x whose union is one
  // (measured: 3 blocks without merging, 2 with).
  const fs::path dir = test::scratch_dir("cli_decompose_merge");
  const fs::path input = generate("spiky-cube", dir);
  const json apart = decompose_and_validate(input, dir / "apart", {"--no-merge"});
  const json merged = decompose_and_validate(input, dir / "merged", {});
  ASSERT_FALSE(apart.empty());
  ASSERT_FALSE(merged.empty());
  EXPECT_EQ(apart["figures"]["merged_pairs"], 0);
  EXPECT_FALSE(apart["options"]["merge_blocks"].get<bool>());
  EXPECT_TRUE(merged["options"]["merge_blocks"].get<bool>());
  EXPECT_EQ(merged["options"]["split_below"].get<double>(), 0.05);
  const int pairs = merged["figures"]["merged_pairs"].get<int>();
  EXPECT_GE(pairs, 1);
  EXPECT_EQ(merged["blocks"].size() + pairs, apart["blocks"].size());
  int absorbed = 0;
  for (const json& b : merged["blocks"]) absorbed += static_cast<int>(b["merged_orders"].size());
  EXPECT_GE(absorbed, pairs);  // a block split between two neighbours is listed by both
}

TEST(CliDecompose, StopAfterBoxesWritesTheCandidates) {
  const fs::path dir = test::scratch_dir("cli_decompose_boxes");
  const fs::path input = generate("l-shape", dir);
  const auto result = run_cli({"decompose", input.string(), "-o", (dir / "out").string(), "-q",
                               "--orientation", "none", "--stop-after", "boxes"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json boxes = read_json(dir / "out" / "boxes.json");
  EXPECT_FALSE(boxes.empty());
  EXPECT_TRUE(fs::exists(dir / "out" / "boxes.obj"));
  EXPECT_FALSE(fs::exists(dir / "out" / "decomposition.json"));
}

TEST(CliDecompose, BadArgumentsAndInputsGetTheirExitCodes) {
  const fs::path dir = test::scratch_dir("cli_decompose_errors");
  const fs::path input = generate("box", dir);
  const std::string out = (dir / "out").string();
  EXPECT_EQ(run_cli({"decompose", input.string(), "-o", out, "--max-height", "-1"}).exit_code, 2);
  EXPECT_EQ(run_cli({"decompose", input.string(), "-o", out, "--growth", "magic"}).exit_code, 2);
  const auto split = run_cli({"decompose", input.string(), "-o", out, "--split-below", "1.5"});
  EXPECT_EQ(split.exit_code, 2);
  EXPECT_NE(split.err.find("--split-below"), std::string::npos) << split.err;
  EXPECT_EQ(run_cli({"decompose", input.string()}).exit_code, 2);  // no -o
  EXPECT_EQ(run_cli({"decompose", input.string(), "-o", out, "--converged-sets", "65"}).exit_code,
            2);
  EXPECT_EQ(run_cli({"decompose", input.string(), "-o", out, "--cut-sets", "0"}).exit_code, 2);
  // A spacing given is kept or refused, never coarsened behind the user's back.
  const auto fine = run_cli({"decompose", input.string(), "-o", out, "--grid-spacing", "0.01"});
  EXPECT_EQ(fine.exit_code, 2);
  EXPECT_NE(fine.err.find("--grid-spacing"), std::string::npos) << fine.err;
  const auto missing = run_cli({"decompose", (dir / "nothing.obj").string(), "-o", out});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("nothing.obj"), std::string::npos) << missing.err;
  test::write_file(dir / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto open = run_cli({"decompose", (dir / "open.obj").string(), "-o", out});
  EXPECT_EQ(open.exit_code, 3) << open.err;
  EXPECT_FALSE(fs::exists(out));  // nothing half-written
}

// The shared models with the paper's height settings (../shared/models/README.md).
struct SharedCase {
  std::string file;
  std::vector<std::string> options;
};

// Names the case in test listings (GoogleTest would print the struct's bytes).
void PrintTo(const SharedCase& c, std::ostream* os) {
  *os << c.file;
}

class SharedModel : public ::testing::TestWithParam<SharedCase> {};

TEST_P(SharedModel, DecomposesIntoValidBlocks) {
  const auto models = test::shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models is absent";
  const fs::path input = *models / GetParam().file;
  const fs::path dir = test::scratch_dir("cli_decompose_" + input.stem().string());
  std::vector<std::string> options = {"--orientation", "none"};
  options.insert(options.end(), GetParam().options.begin(), GetParam().options.end());
  decompose_and_validate(input, dir / "out", options);
}

INSTANTIATE_TEST_SUITE_P(
    Paper, SharedModel,
    ::testing::Values(SharedCase{"airplane.obj", {}},
                      SharedCase{"cube-spike.obj", {"--max-height", "0.4"}},
                      SharedCase{"egea-smooth.obj", {"--max-height", "0.1"}},
                      SharedCase{"maxplank-smooth.obj", {}},
                      SharedCase{"moai.obj", {"--max-height", "0.225"}},
                      // Not a paper setting: the unsmoothed bust, whose clips once rounded
                      // into a self-intersecting block (now welded, region_clip.hpp).
                      SharedCase{"maxplank.obj", {}}),
    [](const auto& info) {
      std::string name = fs::path(info.param.file).stem().string();
      std::erase(name, '-');
      return name;
    });

}  // namespace
}  // namespace hfb
