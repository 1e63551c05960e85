// The files for the machine and the assembly: fabrication poses, height maps, 3MF, glb and the
// assembly order's sweep test, each checked against an independent computation.
#include "hfb/export/fabrication.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <png.h>

#include "hfb/export/assembly.hpp"
#include "hfb/export/decompose_file.hpp"
#include "hfb/export/fabrication_pose.hpp"
#include "hfb/export/gltf.hpp"
#include "hfb/export/heightmap.hpp"
#include "hfb/export/threemf.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/meshes.hpp"
#include "support/support.hpp"
#include "support/zip_reader.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

// An axis-aligned box [lo, hi] as a closed mesh.
Mesh box_mesh(const Vec3& lo, const Vec3& hi) {
  const Vec3 size = hi - lo;
  Mesh mesh = shapes::box({size.x(), size.y(), size.z(), 2});
  for (Vec3& v : mesh.vertices) v += lo;
  return mesh;
}

Block block(const Mesh& mesh, Direction direction, int order) {
  Block b;
  b.mesh = mesh;
  b.direction = direction;
  b.order = order;
  b.volume = signed_volume(mesh);
  return b;
}

// A rotation that is no signed permutation, so that frames cannot be confused.
Eigen::Matrix3d tilted() {
  return (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) *
          Eigen::AngleAxisd(-0.7, Vec3(1, 2, 0.5).normalized()))
      .toRotationMatrix();
}

Vec3 transformed(const Eigen::Matrix4d& t, const Vec3& p) {
  return t.topLeftCorner<3, 3>() * p + t.topRightCorner<3, 1>();
}

TEST(FabricationPose, TurnsEveryDirectionUprightOntoTheOriginInMillimetres) {
  const Mesh block_cm = box_mesh(Vec3(1, 2, 3), Vec3(3, 5, 7));  // 2 x 3 x 4 cm
  const Eigen::Matrix3d rotation = tilted();
  for (Direction d : all_directions) {
    SCOPED_TRACE(std::string(to_string(d)));
    const FabricationPose pose = fabrication_pose(block_cm, d, rotation, Unit::cm);
    EXPECT_NEAR(pose.turn.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((pose.turn * unit_vector(d)).isApprox(Vec3::UnitZ()));
    const Mesh laid = apply_pose(block_cm, pose);
    const Box box = bounding_box(laid);
    EXPECT_EQ(box.lo, Vec3::Zero());  // exactly: the base on z = 0, the stock's corner at 0
    EXPECT_NEAR(box.hi.z(), 10.0 * (Vec3(2, 3, 4))[axis_of(d)], 1e-9);
    EXPECT_TRUE(box.extent().isApprox(pose.stock_mm));
    EXPECT_GE(pose.stock_mm.x(), pose.stock_mm.y());  // the longer side along X
    // Back in the assembly: the input frame in millimetres, by a rigid transform.
    const Eigen::Matrix3d back = pose.to_assembly_mm.topLeftCorner<3, 3>();
    EXPECT_TRUE((back.transpose() * back).isIdentity(1e-12));
    EXPECT_NEAR(back.determinant(), 1.0, 1e-12);
    for (std::size_t v = 0; v < laid.vertices.size(); ++v) {
      const Vec3 expected = 10.0 * (rotation.transpose() * block_cm.vertices[v]);
      EXPECT_LT((transformed(pose.to_assembly_mm, laid.vertices[v]) - expected).norm(), 1e-9);
    }
  }
}

TEST(FabricationPose, TurnsTheFootprintWhenOnlyThatFitsTheChamber) {
  const Mesh block_mm = box_mesh(Vec3::Zero(), Vec3(50, 30, 10));
  const FabricationPose free =
      fabrication_pose(block_mm, Direction::pos_z, Eigen::Matrix3d::Identity(), Unit::mm);
  EXPECT_TRUE(free.stock_mm.isApprox(Vec3(50, 30, 10)));
  const FabricationPose narrow = fabrication_pose(
      block_mm, Direction::pos_z, Eigen::Matrix3d::Identity(), Unit::mm, Vec3(40, 60, 20));
  EXPECT_TRUE(narrow.stock_mm.isApprox(Vec3(30, 50, 10)));
}

struct PngImage {
  int width = 0, height = 0, bit_depth = 0, colour_type = -1;
  png_uint_32 pixels_per_metre = 0;
  std::vector<std::uint16_t> values;
};

PngImage read_png16(const fs::path& path) {
  PngImage image;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return image;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(file);
    return PngImage{};
  }
  png_init_io(png, file);
  png_read_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.bit_depth = png_get_bit_depth(png, info);
  image.colour_type = png_get_color_type(png, info);
  int unit = 0;
  png_uint_32 y_resolution = 0;
  png_get_pHYs(png, info, &image.pixels_per_metre, &y_resolution, &unit);
  std::vector<png_byte> row(png_get_rowbytes(png, info));
  for (int r = 0; r < image.height; ++r) {
    png_read_row(png, row.data(), nullptr);
    for (int c = 0; c < image.width && image.bit_depth == 16; ++c)
      image.values.push_back(static_cast<std::uint16_t>(row[2 * c] << 8 | row[2 * c + 1]));
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(file);
  return image;
}

TEST(HeightMap, SamplesTheTopOfEachPixelAndWritesSixteenBits) {
  // Two steps along x: x in [0, 10] mm is 10 mm high, x in [10, 20] mm is 20 mm high.
  const Mesh steps = shapes::stairs({2, 10.0, 10.0, 10.0, 4});
  const FabricationPose pose =
      fabrication_pose(steps, Direction::pos_z, Eigen::Matrix3d::Identity(), Unit::mm);
  const HeightMap map = height_map(apply_pose(steps, pose), pose.stock_mm, 2.0);
  ASSERT_EQ(map.width, 40);
  ASSERT_EQ(map.height, 20);
  EXPECT_DOUBLE_EQ(map.millimetres_per_pixel, 0.5);
  EXPECT_NEAR(map.at(5, 10), 10.0, 1e-9);
  EXPECT_NEAR(map.at(30, 0), 20.0, 1e-9);
  EXPECT_NEAR(map.at(39, 19), 20.0, 1e-9);

  const fs::path dir = test::scratch_dir("fabrication-height-map");
  write_height_png(map, dir / "steps.png");
  const PngImage image = read_png16(dir / "steps.png");
  EXPECT_EQ(image.bit_depth, 16);
  EXPECT_EQ(image.colour_type, PNG_COLOR_TYPE_GRAY);
  ASSERT_EQ(image.width, 40);
  ASSERT_EQ(image.height, 20);
  EXPECT_EQ(image.pixels_per_metre, 2000u);
  ASSERT_EQ(image.values.size(), 800u);
  EXPECT_EQ(image.values[10 * 40 + 5], 32768);  // half the top: round(65535 / 2)
  EXPECT_EQ(image.values[30], 65535);

  const nlohmann::json sidecar = height_map_sidecar(map, "steps.png");
  EXPECT_DOUBLE_EQ(sidecar["millimetres_per_pixel"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(sidecar["height_range_mm"][1].get<double>(), 20.0);
}

TEST(HeightMap, LeavesPixelsOutsideTheBlockBlack) {
  const Mesh ball = shapes::sphere({5.0, 3});  // radius 5 mm
  const FabricationPose pose =
      fabrication_pose(ball, Direction::pos_z, Eigen::Matrix3d::Identity(), Unit::mm);
  const HeightMap map = height_map(apply_pose(ball, pose), pose.stock_mm, 4.0);
  EXPECT_EQ(map.at(0, 0), 0.0);
  EXPECT_EQ(map.at(map.width - 1, map.height - 1), 0.0);
  EXPECT_NEAR(map.at(map.width / 2, map.height / 2), pose.stock_mm.z(), 0.05);
}

// The numbers of an XML attribute list such as transform="1 0 0 ...".
std::vector<double> numbers(const std::string& text) {
  std::vector<double> result;
  std::stringstream stream(text);
  for (double v; stream >> v;) result.push_back(v);
  return result;
}

std::vector<LaidBlock> two_laid_blocks(const Eigen::Matrix3d& rotation) {
  std::vector<LaidBlock> laid;
  const std::vector<std::pair<Mesh, Direction>> blocks = {
      {box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1)), Direction::pos_z},
      {box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 3)), Direction::neg_x}};
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const FabricationPose pose =
        fabrication_pose(blocks[i].first, blocks[i].second, rotation, Unit::cm);
    laid.push_back({"block-0" + std::to_string(i), blocks[i].second,
                    apply_pose(blocks[i].first, pose), pose.to_assembly_mm});
  }
  return laid;
}

TEST(ThreeMf, HoldsOneObjectPerBlockPlacedByItsBuildItem) {
  const Eigen::Matrix3d rotation = tilted();
  const std::vector<LaidBlock> laid = two_laid_blocks(rotation);
  const fs::path dir = test::scratch_dir("fabrication-3mf");
  write_threemf(laid, dir / "assembly.3mf");
  const auto entries = test::read_zip(dir / "assembly.3mf");
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_NE(entries.at("[Content_Types].xml").find("3dmanufacturing-3dmodel+xml"),
            std::string::npos);
  EXPECT_NE(entries.at("_rels/.rels").find("Target=\"/3D/3dmodel.model\""), std::string::npos);
  const std::string& model = entries.at("3D/3dmodel.model");
  EXPECT_NE(model.find("<model unit=\"millimeter\""), std::string::npos);

  // Objects with their vertices, and build items with their transforms.
  const std::regex object_pattern(
      R"re(<object id="(\d+)" type="model" name="([^"]+)">([\s\S]*?)</object>)re");
  const std::regex vertex_pattern(R"re(<vertex x="([^"]+)" y="([^"]+)" z="([^"]+)"/>)re");
  const std::regex item_pattern(R"re(<item objectid="(\d+)" transform="([^"]+)"/>)re");
  std::vector<std::vector<Vec3>> objects;
  for (std::sregex_iterator it(model.begin(), model.end(), object_pattern), end; it != end; ++it) {
    EXPECT_EQ((*it)[1].str(), std::to_string(objects.size() + 1));
    EXPECT_EQ((*it)[2].str(), laid[objects.size()].name);
    const std::string body = (*it)[3].str();
    std::vector<Vec3> vertices;
    for (std::sregex_iterator v(body.begin(), body.end(), vertex_pattern); v != end; ++v)
      vertices.emplace_back(std::stod((*v)[1]), std::stod((*v)[2]), std::stod((*v)[3]));
    objects.push_back(vertices);
  }
  ASSERT_EQ(objects.size(), 2u);
  int items = 0;
  for (std::sregex_iterator it(model.begin(), model.end(), item_pattern), end; it != end; ++it) {
    const int object = std::stoi((*it)[1]) - 1;
    ASSERT_TRUE(object == 0 || object == 1);
    const std::vector<double> m = numbers((*it)[2]);
    ASSERT_EQ(m.size(), 12u);
    ++items;
    // 3MF: [x y z 1] * M. The placed vertices must be the block's input-frame corners in mm.
    const Box expected_box = [&] {
      Box box;
      for (const Vec3& v : (object == 0 ? box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1))
                                        : box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 3)))
                               .vertices)
        box.extend(10.0 * (rotation.transpose() * v));
      return box;
    }();
    Box placed;
    for (const Vec3& v : objects[object]) {
      EXPECT_GE(v.minCoeff(), 0.0);
      placed.extend(Vec3(v.x() * m[0] + v.y() * m[3] + v.z() * m[6] + m[9],
                         v.x() * m[1] + v.y() * m[4] + v.z() * m[7] + m[10],
                         v.x() * m[2] + v.y() * m[5] + v.z() * m[8] + m[11]));
    }
    EXPECT_LT((placed.lo - expected_box.lo).norm(), 1e-9);
    EXPECT_LT((placed.hi - expected_box.hi).norm(), 1e-9);
  }
  EXPECT_EQ(items, 2);
}

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

TEST(Glb, HasAValidHeaderJsonChunkAndPlacedNodes) {
  const Eigen::Matrix3d rotation = tilted();
  const std::vector<LaidBlock> laid = two_laid_blocks(rotation);
  const std::string glb = glb_bytes(laid);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(glb, 4), 2u);
  EXPECT_EQ(u32(glb, 8), glb.size());
  const std::uint32_t json_length = u32(glb, 12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(glb.substr(16, 4), std::string("JSON", 4));
  const nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(glb.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  const std::string bin = glb.substr(bin_at + 8, u32(glb, bin_at));
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  ASSERT_EQ(gltf["nodes"].size(), 2u);
  EXPECT_EQ(gltf["materials"].size(), 2u);  // +z and -x
  for (int i = 0; i < 2; ++i) {
    const auto& node = gltf["nodes"][i];
    EXPECT_EQ(node["name"], laid[i].name);
    const auto& primitive = gltf["meshes"][node["mesh"].get<int>()]["primitives"][0];
    const auto& positions = gltf["accessors"][primitive["attributes"]["POSITION"].get<int>()];
    const auto& view = gltf["bufferViews"][positions["bufferView"].get<int>()];
    EXPECT_EQ(positions["count"], laid[i].mesh_mm.vertices.size());
    EXPECT_EQ(gltf["accessors"][primitive["indices"].get<int>()]["count"],
              3 * laid[i].mesh_mm.faces.size());
    Eigen::Matrix4d m;
    for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = node["matrix"][k].get<double>();
    // First vertex: stored in metres of the pose; placed, it is the input-frame point in
    // metres with Z up turned to Y up.
    float xyz[3];
    std::memcpy(xyz, bin.data() + view["byteOffset"].get<std::size_t>(), sizeof xyz);
    const Vec3 stored(xyz[0], xyz[1], xyz[2]);
    EXPECT_LT((1000.0 * stored - laid[i].mesh_mm.vertices[0]).norm(), 1e-4);
    const Vec3 assembly_m = 1e-3 * transformed(laid[i].to_assembly_mm, laid[i].mesh_mm.vertices[0]);
    const Vec3 y_up(assembly_m.x(), assembly_m.z(), -assembly_m.y());
    EXPECT_LT((transformed(m, stored) - y_up).norm(), 1e-6);
  }
}

TEST(AssemblySweep, NeighboursBesideOrBelowDoNotBlock) {
  const Mesh block = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const double tolerance = 1e-9;
  // A taller neighbour beside it, a slab below it, a wall of a pocket around it.
  EXPECT_FALSE(
      blocks_insertion(block, Direction::pos_z, box_mesh(Vec3(1, 0, 0), Vec3(2, 1, 5)), tolerance));
  EXPECT_FALSE(blocks_insertion(block, Direction::pos_z, box_mesh(Vec3(-1, -1, -1), Vec3(2, 2, 0)),
                                tolerance));
  // Above it: blocks along -z, but not along -x (sliding in from +x).
  const Mesh lid = box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 2));
  EXPECT_TRUE(blocks_insertion(block, Direction::pos_z, lid, tolerance));
  EXPECT_FALSE(blocks_insertion(block, Direction::pos_x, lid, tolerance));
  // Partly above it: a corner overlap of 0.25 x 0.25 still blocks.
  EXPECT_TRUE(blocks_insertion(block, Direction::pos_z,
                               box_mesh(Vec3(0.75, 0.75, 3), Vec3(2, 2, 4)), tolerance));
  // Along -x, the placed block on the +x side blocks.
  EXPECT_TRUE(blocks_insertion(block, Direction::pos_x, box_mesh(Vec3(3, 0.5, 0), Vec3(4, 2, 1)),
                               tolerance));
  EXPECT_FALSE(blocks_insertion(block, Direction::neg_x, box_mesh(Vec3(3, 0.5, 0), Vec3(4, 2, 1)),
                                tolerance));
}

TEST(AssemblySweep, SlidingSurfaceFirstIsTheSweepAlongTheOtherWay) {
  const Mesh block = box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 2));
  const Mesh below = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Mesh above = box_mesh(Vec3(0, 0, 2), Vec3(1, 1, 3));
  const double tolerance = 1e-9;
  // Milled along +z: base first it comes down from above, surface first up from below.
  EXPECT_TRUE(blocks_insertion(block, Direction::pos_z, above, tolerance));
  EXPECT_FALSE(blocks_insertion(block, Direction::pos_z, below, tolerance));
  EXPECT_TRUE(blocks_insertion(block, Direction::neg_z, below, tolerance));
  EXPECT_FALSE(blocks_insertion(block, Direction::neg_z, above, tolerance));
}

TEST(AssemblyPlan, ALidSlidesInSurfaceFirstWhenItsBaseSideIsTaken) {
  // Two slabs milled along +z, the bottom one processed first: the inverse processing order
  // places the top one first, and the bottom one then comes up from below, surface first.
  const std::vector<Block> blocks = {
      block(box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 1)), Direction::pos_z, 0),
      block(box_mesh(Vec3(0, 0, 1), Vec3(2, 2, 2)), Direction::pos_z, 1)};
  const AssemblyPlan plan = plan_assembly(blocks, 1e-9);
  ASSERT_EQ(plan.order.size(), 2u);
  EXPECT_EQ(plan.order[0].block, 1);
  EXPECT_EQ(plan.order[0].insertion, Direction::neg_z);  // nothing placed: base first
  EXPECT_EQ(plan.order[1].block, 0);
  EXPECT_EQ(plan.order[1].insertion, Direction::pos_z);
  EXPECT_TRUE(plan.collision_free());
}

TEST(AssemblyPlan, ReordersStackedSlabsProcessedOutOfOrder) {
  // Three slabs stacked along z, all milled along +z; processed middle first and bottom last,
  // so that the inverse processing order (bottom, top, middle) leaves the middle slab between
  // the others, blocked from above and from below.
  const std::vector<Block> blocks = {
      block(box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 1)), Direction::pos_z, 2),
      block(box_mesh(Vec3(0, 0, 2), Vec3(2, 2, 3)), Direction::pos_z, 1),
      block(box_mesh(Vec3(0, 0, 1), Vec3(2, 2, 2)), Direction::pos_z, 0)};
  const AssemblyPlan plan = plan_assembly(blocks, 1e-9);
  ASSERT_EQ(plan.inverse_processing.size(), 3u);
  EXPECT_EQ(plan.inverse_processing[0].block, 0);
  EXPECT_EQ(plan.inverse_processing[1].block, 1);
  EXPECT_TRUE(plan.inverse_processing[1].blocked_by.empty());
  EXPECT_EQ(plan.inverse_processing[2].block, 2);
  EXPECT_EQ(plan.inverse_processing[2].insertion, Direction::neg_z);  // a tie: base first
  EXPECT_EQ(plan.inverse_processing[2].blocked_by, (std::vector<int>{1}));
  ASSERT_EQ(plan.order.size(), 3u);
  EXPECT_EQ(plan.order[0].block, 0);
  EXPECT_EQ(plan.order[1].block, 2);
  EXPECT_EQ(plan.order[2].block, 1);
  for (const AssemblyStep& step : plan.order) EXPECT_EQ(step.insertion, Direction::neg_z);
  EXPECT_TRUE(plan.collision_free());
}

TEST(AssemblyPlan, ReportsABlockLockedBetweenOthers) {
  // A U milled along +z and, milled along +x, a block in its channel with a second part under
  // the U's bar: whichever goes first, the other is in its way both down and up its axis.
  const Mesh bar_and_left = test::combined(box_mesh(Vec3(0, 0, 0), Vec3(3, 1, 1)),
                                           box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 2)));
  const Mesh u = test::combined(bar_and_left, box_mesh(Vec3(2, 0, 1), Vec3(3, 1, 2)));
  const Mesh inside_and_under = test::combined(box_mesh(Vec3(1, 0, 1), Vec3(2, 1, 2)),
                                               box_mesh(Vec3(1, 0, -1), Vec3(2, 1, 0)));
  const std::vector<Block> blocks = {block(u, Direction::pos_z, 1),
                                     block(inside_and_under, Direction::pos_x, 0)};
  const AssemblyPlan plan = plan_assembly(blocks, 1e-9);
  EXPECT_FALSE(plan.collision_free());
  ASSERT_EQ(plan.order.size(), 2u);
  EXPECT_EQ(plan.order[0].block, 0);  // the inverse processing order is kept
  EXPECT_EQ(plan.order[1].blocked_by, (std::vector<int>{0}));
  // Without the part under the bar the pair assembles: the block first (once the U is in
  // place, an upright is in its way either way), then the U up from below, surface first.
  const std::vector<Block> open = {
      blocks[0], block(box_mesh(Vec3(1, 0, 1), Vec3(2, 1, 2)), Direction::pos_x, 0)};
  const AssemblyPlan open_plan = plan_assembly(open, 1e-9);
  EXPECT_TRUE(open_plan.collision_free());
  ASSERT_EQ(open_plan.order.size(), 2u);
  EXPECT_EQ(open_plan.order[0].block, 1);
  EXPECT_EQ(open_plan.order[1].block, 0);
  EXPECT_EQ(open_plan.order[1].insertion, Direction::pos_z);
}

TEST(FabricationFiles, ReportTheBlockThatDoesNotFitTheChamberAndTheAssemblyOrder) {
  Decomposition d;
  d.blocks.blocks = {block(box_mesh(Vec3(0, 0, 0), Vec3(50, 30, 10)), Direction::pos_z, 0),
                     block(box_mesh(Vec3(0, 0, 10), Vec3(50, 30, 130)), Direction::pos_z, 1)};
  DecomposeOptions options;
  options.chamber_mm = Vec3(100, 100, 100);
  const fs::path dir = test::scratch_dir("fabrication-files");
  nlohmann::json manifest;
  const std::vector<std::string> warnings = write_fabrication(d, options, dir, manifest);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("block-01"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("height 120.000 mm exceeds the chamber's Z 100.000 mm"),
            std::string::npos)
      << warnings[0];
  EXPECT_FALSE(manifest["chamber"]["all_fit"].get<bool>());
  ASSERT_EQ(manifest["chamber"]["not_fitting"].size(), 1u);
  EXPECT_EQ(manifest["chamber"]["not_fitting"][0]["block"], 1);
  EXPECT_TRUE(manifest["blocks"][0]["fabrication"]["fits_chamber"].get<bool>());
  EXPECT_FALSE(manifest["blocks"][1]["fabrication"]["fits_chamber"].get<bool>());
  // Processed bottom first, so the inverse order puts the top slab first; the bottom one then
  // comes up from below, surface first.
  EXPECT_EQ(manifest["assembly"]["order"], nlohmann::json::array({1, 0}));
  EXPECT_FALSE(manifest["assembly"]["reordered"].get<bool>());
  EXPECT_TRUE(manifest["assembly"]["collision_free"].get<bool>());
  EXPECT_EQ(manifest["blocks"][0]["fabrication"]["insertion_direction"], "+z");
  EXPECT_EQ(manifest["blocks"][1]["fabrication"]["insertion_direction"], "-z");
  for (const char* file : {"fabrication/block-00.stl", "fabrication/block-01-height.png",
                           "fabrication/block-01-height.json", "assembly.3mf", "assembly.glb"})
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
}

TEST(FabricationFiles, ReportABlockThinnerThanAMillimetre) {
  Decomposition d;
  d.blocks.blocks = {block(box_mesh(Vec3(0, 0, 0), Vec3(50, 30, 10)), Direction::pos_z, 0),
                     block(box_mesh(Vec3(0, 0, 10), Vec3(50, 0.25, 12)), Direction::pos_z, 1)};
  const fs::path dir = test::scratch_dir("fabrication-thin");
  nlohmann::json manifest;
  const std::vector<std::string> warnings = write_fabrication(d, DecomposeOptions{}, dir, manifest);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("block-01 (stock 50.000 x 0.250 x 2.000 mm) is 0.250 mm thin"),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("25 mm^3"), std::string::npos) << warnings[0];
  EXPECT_FALSE(manifest["blocks"][0]["fabrication"]["thin"].get<bool>());
  EXPECT_TRUE(manifest["blocks"][1]["fabrication"]["thin"].get<bool>());
  // In centimetres the same block is 2.5 mm thin: no warning.
  DecomposeOptions cm;
  cm.unit = Unit::cm;
  nlohmann::json cm_manifest;
  EXPECT_TRUE(
      write_fabrication(d, cm, test::scratch_dir("fabrication-thin-cm"), cm_manifest).empty());
}

// Many thin blocks (a sculpture's slivers) or blocks that cannot slide in make one warning
// each, naming the thinnest, or the first in assembly order, rather than a line per block.
TEST(FabricationFiles, ManyThinOrLockedBlocksAreSummedUpInOneWarningEach) {
  Decomposition d;
  d.blocks.blocks = {block(box_mesh(Vec3(0, 0, 0), Vec3(50, 30, 10)), Direction::pos_z, 0)};
  const double thickness[] = {0.5, 0.2, 0.4, 0.1, 0.3};  // mm, stacked on the base
  double z = 10.0;
  for (const double t : thickness) {
    const int order = static_cast<int>(d.blocks.blocks.size());
    d.blocks.blocks.push_back(
        block(box_mesh(Vec3(0, 0, z), Vec3(50, 30, z + t)), Direction::pos_z, order));
    z += t;
  }
  // Four U-and-locked-block pairs side by side (AssemblyPlan.ReportsABlockLockedBetweenOthers).
  for (int k = 0; k < 4; ++k) {
    const Vec3 shift(100.0 + 10.0 * k, 0, 0);
    const Mesh u =
        test::combined(test::combined(box_mesh(shift + Vec3(0, 0, 0), shift + Vec3(3, 1, 1)),
                                      box_mesh(shift + Vec3(0, 0, 1), shift + Vec3(1, 1, 2))),
                       box_mesh(shift + Vec3(2, 0, 1), shift + Vec3(3, 1, 2)));
    const Mesh locked = test::combined(box_mesh(shift + Vec3(1, 0, 1), shift + Vec3(2, 1, 2)),
                                       box_mesh(shift + Vec3(1, 0, -1), shift + Vec3(2, 1, 0)));
    const int order = static_cast<int>(d.blocks.blocks.size());
    d.blocks.blocks.push_back(block(u, Direction::pos_z, order + 1));
    d.blocks.blocks.push_back(block(locked, Direction::pos_x, order));
  }
  nlohmann::json manifest;
  const std::vector<std::string> warnings = write_fabrication(
      d, DecomposeOptions{}, test::scratch_dir("fabrication-many-thin"), manifest);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0].find("5 blocks are under 1 mm thin"), 0U) << warnings[0];
  EXPECT_NE(warnings[0].find("the thinnest: block-04 (0.100 mm), block-02 (0.200 mm) and "
                             "block-05 (0.300 mm)"),
            std::string::npos)
      << warnings[0];
  EXPECT_EQ(warnings[0].find("block-01"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("2.25e+03 mm^3"), std::string::npos) << warnings[0];
  for (int i = 1; i <= 5; ++i)
    EXPECT_TRUE(manifest["blocks"][i]["fabrication"]["thin"].get<bool>());
  EXPECT_FALSE(manifest["blocks"][0]["fabrication"]["thin"].get<bool>());
  EXPECT_EQ(warnings[1].find("4 blocks cannot slide into place in any assembly order found; the "
                             "first: "),
            0U)
      << warnings[1];
  EXPECT_NE(warnings[1].find("in the way"), std::string::npos) << warnings[1];
  int stuck = 0;
  for (const auto& step : manifest["assembly"]["steps"])
    stuck += step["blocked_by"].empty() ? 0 : 1;
  EXPECT_EQ(stuck, 4);
}

// The CLI prints it after the run: the blocks of a covering the time limit stopped may differ
// from run to run.
TEST(DecomposeFile, WarnsWhenTheTimeLimitStoppedACovering) {
  Decomposition d;
  DecomposeOptions options;
  options.cover.time_limit_seconds = 2.5;
  d.candidate_set_trials.resize(3);
  EXPECT_EQ(covering_time_warning(d, options), "");
  d.candidate_set_trials[0].cover_time_limited = true;
  d.candidate_set_trials[2].cover_time_limited = true;
  const std::string warning = covering_time_warning(d, options);
  EXPECT_EQ(warning.rfind("2 of 3 candidate sets' coverings stopped at the time limit", 0), 0u)
      << warning;
  EXPECT_NE(warning.find("--cover-time-limit 2.5 s"), std::string::npos) << warning;
}

// Many tiny blocks, as a raw scan gives, bring a hint at --simplify, unless the user smoothed
// or simplified already.
TEST(DecomposeFile, ManyTinyBlocksHintAtSimplifying) {
  Decomposition d;
  DecomposeOptions options;
  d.blocks.blocks.resize(5);
  d.blocks.blocks[0].volume = 10000.0;
  for (std::size_t i = 1; i < 4; ++i) d.blocks.blocks[i].volume = 1.0;
  d.blocks.blocks[4].volume = 100.0;  // 1 % of the whole: not tiny
  EXPECT_EQ(simplify_hint(d, options), "");
  d.blocks.blocks[4].volume = 5.0;
  const std::string hint = simplify_hint(d, options);
  EXPECT_EQ(hint.rfind("4 of the 5 blocks hold under 0.1 % of the volume each", 0), 0U) << hint;
  EXPECT_NE(hint.find("--simplify 0.02"), std::string::npos) << hint;
  options.simplify.max_deviation = 0.01;
  EXPECT_EQ(simplify_hint(d, options), "");
  options.simplify.max_deviation = 0.0;
  options.smooth.iterations = 10;
  EXPECT_EQ(simplify_hint(d, options), "");
  options.smooth.iterations = 0;
  d.faithfulness.emplace();
  d.faithfulness->source = "given";
  EXPECT_EQ(simplify_hint(d, options), "");
  d.faithfulness->source = "blunted";  // blunting is not smoothing by request
  EXPECT_EQ(simplify_hint(d, options), hint);
}

}  // namespace
}  // namespace hfb
