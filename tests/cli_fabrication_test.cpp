// hfblocks decompose writes the files for the machine and the assembly: block STLs in their
// milling pose in millimetres, height maps, assembly.3mf and assembly.glb, and describes them
// in decomposition.json.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/mesh/io.hpp"

#include "support/support.hpp"
#include "support/zip_reader.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using test::run_cli;

Box file_box(const fs::path& path) {
  Box box;
  for (const Vec3& p : read_polygon_soup(path).points) box.extend(p);
  return box;
}

TEST(CliFabrication, WritesPosedStlsHeightMapsAndAssemblyFiles) {
  const fs::path dir = test::scratch_dir("cli-fabrication");
  const fs::path input = dir / "l.obj";
  ASSERT_EQ(run_cli({"generate", "l-shape", "-o", input.string()}).exit_code, 0);
  const fs::path out = dir / "out";
  const auto result = run_cli({"decompose", input.string(), "-o", out.string(), "--unit", "cm",
                               "--orientation", "none", "--heightmap-resolution", "5", "-q"});
  ASSERT_EQ(result.exit_code, 0) << result.err << result.out;
  const auto manifest = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  const auto& blocks = manifest["blocks"];
  ASSERT_GE(blocks.size(), 1u);
  EXPECT_DOUBLE_EQ(manifest["fabrication"]["millimetres_per_model_unit"].get<double>(), 10.0);
  std::vector<int> assembly_order = manifest["assembly"]["order"].get<std::vector<int>>();
  std::sort(assembly_order.begin(), assembly_order.end());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    SCOPED_TRACE(blocks[i]["file"].get<std::string>());
    EXPECT_EQ(assembly_order[i], static_cast<int>(i));  // a permutation of the blocks
    const auto& fabrication = blocks[i]["fabrication"];
    const Box stl = file_box(out / fabrication["stl"].get<std::string>());
    const Box input_frame = file_box(out / blocks[i]["file"].get<std::string>());
    EXPECT_EQ(stl.lo, Vec3::Zero());
    const int axis = axis_of(*parse_direction(blocks[i]["direction"].get<std::string>()));
    // Millimetres from centimetres, the milling axis upright (rotation: identity).
    EXPECT_NEAR(stl.hi.z(), 10.0 * input_frame.extent()[axis], 1e-4);
    EXPECT_NEAR(stl.extent().sum(), 10.0 * input_frame.extent().sum(), 1e-4);
    const auto stock = fabrication["stock_mm"].get<std::vector<double>>();
    EXPECT_NEAR(stock[2], stl.hi.z(), 1e-4);
    const auto sidecar = nlohmann::json::parse(
        test::read_file(out / fabrication["height_map_sidecar"].get<std::string>()));
    EXPECT_DOUBLE_EQ(sidecar["millimetres_per_pixel"].get<double>(), 0.2);
    EXPECT_TRUE(fs::is_regular_file(out / fabrication["height_map"].get<std::string>()));
    EXPECT_EQ(fabrication["to_assembly_mm"].size(), 4u);
    EXPECT_TRUE(fabrication.contains("assembly_step"));
    EXPECT_EQ(fabrication["insertion_direction"],
              to_string(opposite(*parse_direction(blocks[i]["direction"].get<std::string>()))));
  }
  const auto package = test::read_zip(out / "assembly.3mf");
  const std::string& model = package.at("3D/3dmodel.model");
  std::size_t objects = 0;
  for (std::size_t at = model.find("<object "); at != std::string::npos;
       at = model.find("<object ", at + 1))
    ++objects;
  EXPECT_EQ(objects, blocks.size());
  const std::string glb = test::read_file(out / "assembly.glb");
  ASSERT_GT(glb.size(), 20u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
}

}  // namespace
}  // namespace hfb
