// The validator must accept valid decompositions and reject each kind of broken one for the
// right reason, and only that reason.
#include "hfb/validate/validate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/load.hpp"

#include "support/box_union.hpp"
#include "support/support.hpp"

namespace hfb {
namespace {

using test::box;
using test::union_of_boxes;

struct Decomposition {
  std::string name;
  Mesh solid;
  std::vector<BlockInput> blocks;
};

BlockInput block(const std::vector<Box>& boxes, Direction d, std::string name) {
  return {union_of_boxes(boxes), d, std::move(name), std::nullopt};
}

/// A cube cut in two slabs at z = 1.
Decomposition cube_in_two() {
  return {"cube",
          union_of_boxes({box(0, 0, 0, 2, 2, 2)}),
          {block({box(0, 0, 0, 2, 2, 1)}, Direction::pos_z, "lower"),
           block({box(0, 0, 1, 2, 2, 2)}, Direction::neg_z, "upper")}};
}

/// An L in the xz-plane: a foot [0,2]x[0,1] and a leg [0,1]x[1,2]. The lower block is an L
/// itself (foot plus the leg's first half), a height field along +z but not along -z.
Decomposition l_shape_in_two() {
  return {"L",
          union_of_boxes({box(0, 0, 0, 2, 1, 1), box(0, 0, 1, 1, 1, 2)}),
          {block({box(0, 0, 0, 2, 1, 1), box(0, 0, 1, 1, 1, 1.5)}, Direction::pos_z, "foot"),
           block({box(0, 0, 1.5, 1, 1, 2)}, Direction::pos_z, "leg")}};
}

/// A stem [1,2]^2 x [0,2] under a cap [0,3]^2 x [2,3]. The middle block is a T (stem plus
/// the cap's middle strip), milled from below (-z, base on top); the cap's two side strips
/// are boxes.
Decomposition mushroom_in_three() {
  return {"mushroom",
          union_of_boxes({box(1, 1, 0, 2, 2, 2), box(0, 0, 2, 3, 3, 3)}),
          {block({box(1, 1, 0, 2, 2, 2), box(1, 0, 2, 2, 3, 3)}, Direction::neg_z, "T"),
           block({box(0, 0, 2, 1, 3, 3)}, Direction::pos_z, "left"),
           block({box(2, 0, 2, 3, 3, 3)}, Direction::pos_z, "right")}};
}

std::multiset<FailureKind> kinds(const ValidationReport& report) {
  std::multiset<FailureKind> out;
  for (const Failure& f : report.failures) out.insert(f.kind);
  return out;
}

std::set<FailureKind> distinct_kinds(const ValidationReport& report) {
  std::set<FailureKind> out;
  for (const Failure& f : report.failures) out.insert(f.kind);
  return out;
}

std::string explain(const ValidationReport& report) {
  return to_text(report);
}

/// The faces of `parts` in one mesh whose coincident vertices are one vertex: what a
/// boolean that produces a non-manifold result writes.
Mesh welded(const std::vector<Mesh>& parts) {
  return merge_coincident_vertices(test::concatenated(parts));
}

/// The faces of `mesh` as a soup, three vertices per face, as read from STL.
Mesh soup_of(const Mesh& mesh) {
  Mesh soup;
  for (const Triangle& t : mesh.faces) {
    const int first = static_cast<int>(soup.vertices.size());
    for (int v : t) soup.vertices.push_back(mesh.vertices[v]);
    soup.faces.push_back({first, first + 1, first + 2});
  }
  return soup;
}

Eigen::Matrix3d rotation(const Vec3& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis.normalized())
      .toRotationMatrix();
}

/// A hand-built decomposition by name (the name also labels the test).
struct Example {
  const char* name;
  Decomposition (*make)();
};
void PrintTo(const Example& example, std::ostream* out) {
  *out << example.name;
}

class HandBuilt : public ::testing::TestWithParam<Example> {};

TEST_P(HandBuilt, ValidDecompositionPasses) {
  const Decomposition d = GetParam().make();
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_TRUE(report.valid) << d.name << "\n" << explain(report);
  EXPECT_EQ(report.block_count, static_cast<int>(d.blocks.size()));
  EXPECT_NEAR(report.total_block_relative, 1.0, 1e-12);
  EXPECT_EQ(report.overlap.total_volume, 0.0);
  EXPECT_EQ(report.coverage.uncovered_samples, 0);
  EXPECT_LT(report.coverage.max_distance_relative, 1e-12);
  EXPECT_EQ(report.containment.outside_samples, 0);
  for (const BlockReport& b : report.blocks) {
    EXPECT_TRUE(b.topology.ok());
    EXPECT_TRUE(b.height_field.ok());
    EXPECT_FALSE(b.direction_inferred);
  }
}

TEST_P(HandBuilt, InferredDirectionsAlsoPass) {
  Decomposition d = GetParam().make();
  for (BlockInput& b : d.blocks) b.direction.reset();
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_TRUE(report.valid) << explain(report);
  for (const BlockReport& b : report.blocks) EXPECT_TRUE(b.direction_inferred);
}

TEST_P(HandBuilt, OverlapFailsForThatReasonOnly) {
  Decomposition d = GetParam().make();
  // Grow the last block (a box) by 0.25 into the solid along -z or sideways: it then
  // overlaps a neighbour but stays inside the solid and keeps covering it.
  Mesh& last = d.blocks.back().mesh;
  const Box b = bounding_box(last);
  const Box grown = d.name == "mushroom"
                        ? box(b.lo.x() - 0.25, b.lo.y(), b.lo.z(), b.hi.x(), b.hi.y(), b.hi.z())
                        : box(b.lo.x(), b.lo.y(), b.lo.z() - 0.25, b.hi.x(), b.hi.y(), b.hi.z());
  last = union_of_boxes({grown});
  // The added slab is 0.25 thick and as wide as the block across the growth direction.
  const double expected = d.name == "mushroom" ? 0.25 * grown.extent().y() * grown.extent().z()
                                               : 0.25 * grown.extent().x() * grown.extent().y();
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(distinct_kinds(report), std::set{FailureKind::overlap}) << explain(report);
  EXPECT_NEAR(report.overlap.total_volume, expected, 1e-12) << explain(report);
}

TEST_P(HandBuilt, GapFailsAsUncoveredOnly) {
  Decomposition d = GetParam().make();
  Mesh& last = d.blocks.back().mesh;
  const Box b = bounding_box(last);
  last = union_of_boxes({box(b.lo.x(), b.lo.y(), b.lo.z() + 0.1, b.hi.x(), b.hi.y(), b.hi.z())});
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(kinds(report), std::multiset{FailureKind::uncovered}) << explain(report);
  EXPECT_GT(report.coverage.uncovered_fraction, 0.0);
  // Mid-gap points are 0.05 from the blocks on either side; the mushroom's cap underside,
  // below the raised block, is 0.1 from it.
  const double max_distance = report.coverage.max_distance_relative * report.diagonal;
  EXPECT_GT(max_distance, 0.04);
  EXPECT_LE(max_distance, 0.1 + 1e-12);
}

TEST_P(HandBuilt, BlockPokingOutsideFailsForThatBlock) {
  Decomposition d = GetParam().make();
  Mesh& last = d.blocks.back().mesh;
  const Box b = bounding_box(last);
  last = union_of_boxes({box(b.lo.x(), b.lo.y(), b.lo.z(), b.hi.x(), b.hi.y(), b.hi.z() + 0.3)});
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_FALSE(report.valid);
  // The solid's top under the raised block is buried in it, hence uncovered as well.
  ASSERT_EQ(kinds(report), (std::multiset{FailureKind::outside_solid, FailureKind::uncovered}))
      << explain(report);
  for (const Failure& f : report.failures) {
    if (f.kind == FailureKind::outside_solid) {
      EXPECT_EQ(f.block, static_cast<int>(d.blocks.size()) - 1);
    }
  }
  EXPECT_NEAR(report.containment.max_distance_relative * report.diagonal, 0.3, 1e-9);
}

TEST_P(HandBuilt, StrayBlockOutsideFailsForThatReasonOnly) {
  Decomposition d = GetParam().make();
  d.blocks.push_back(block({box(10, 10, 10, 11, 11, 11)}, Direction::pos_z, "stray"));
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  ASSERT_EQ(kinds(report), std::multiset{FailureKind::outside_solid}) << explain(report);
  EXPECT_EQ(report.failures[0].block, static_cast<int>(d.blocks.size()) - 1);
  EXPECT_EQ(report.blocks.back().containment.outside_fraction, 1.0);
}

TEST_P(HandBuilt, RotatedInputWithItsRotationPasses) {
  Decomposition d = GetParam().make();
  const Eigen::Matrix3d to_milling = rotation(Vec3(1, 2, 3), 37.0);
  // Stored in the input frame: p_input = R^T p_milling, rounded to doubles.
  const Mesh solid = test::transformed(d.solid, to_milling.transpose());
  for (BlockInput& b : d.blocks) b.mesh = test::transformed(b.mesh, to_milling.transpose());
  const ValidationReport with_rotation = validate_decomposition(solid, d.blocks, {}, to_milling);
  EXPECT_TRUE(with_rotation.valid) << explain(with_rotation);
  const ValidationReport without = validate_decomposition(solid, d.blocks);
  EXPECT_FALSE(without.valid);
  EXPECT_TRUE(distinct_kinds(without).count(FailureKind::not_height_field)) << explain(without);
}

TEST_P(HandBuilt, BlocksRotatedAwayFromTheAxesFail) {
  Decomposition d = GetParam().make();
  const Eigen::Matrix3d tilt = rotation(Vec3(1, 0, 0), 5.0);
  for (BlockInput& b : d.blocks) b.mesh = test::transformed(b.mesh, tilt);
  const Mesh solid = test::transformed(d.solid, tilt);
  const ValidationReport report = validate_decomposition(solid, d.blocks);
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(distinct_kinds(report), std::set{FailureKind::not_height_field}) << explain(report);
  // Every block's base is tilted by 5 degrees: it faces 85 degrees down above the base.
  for (const BlockReport& b : report.blocks)
    EXPECT_NEAR(b.height_field.worst_overhang_deg, 85.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Validate, HandBuilt,
                         ::testing::Values(Example{"Cube", &cube_in_two},
                                           Example{"LShape", &l_shape_in_two},
                                           Example{"Mushroom", &mushroom_in_three}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Validate, UpsideDownBlockFailsAsNotHeightFieldOnly) {
  for (auto make : {&l_shape_in_two, &mushroom_in_three}) {
    Decomposition d = make();
    d.blocks[0].direction = opposite(*d.blocks[0].direction);
    const ValidationReport report = validate_decomposition(d.solid, d.blocks);
    EXPECT_FALSE(report.valid);
    ASSERT_EQ(kinds(report), std::multiset{FailureKind::not_height_field}) << d.name << "\n"
                                                                           << explain(report);
    EXPECT_EQ(report.failures[0].block, 0);
    EXPECT_DOUBLE_EQ(report.blocks[0].height_field.worst_overhang_deg, 90.0);
  }
}

TEST(Validate, MushroomUndersideArea) {
  Decomposition d = mushroom_in_three();
  const HeightFieldReport upside_down =
      check_height_field(d.blocks[0].mesh, Direction::pos_z, 1e-9, 0.0);
  // The T's cap strip overhangs the stem by 1 x 1 on each side.
  EXPECT_EQ(upside_down.violating_area, 2.0);
  EXPECT_EQ(upside_down.base, 0.0);
  const HeightFieldReport right_way =
      check_height_field(d.blocks[0].mesh, Direction::neg_z, 1e-9, 0.0);
  EXPECT_TRUE(right_way.ok());
  EXPECT_EQ(right_way.base, 3.0);
  EXPECT_EQ(right_way.base_area, 3.0);
}

TEST(Validate, InnerVoidsAreAllowed) {
  // A 3x3x3 cube as a hollow shell of six blocks: the middle cell is in no block.
  const Mesh solid = union_of_boxes({box(0, 0, 0, 3, 3, 3)});
  const std::vector<BlockInput> blocks = {
      block({box(0, 0, 0, 3, 3, 1)}, Direction::pos_z, "bottom"),
      block({box(0, 0, 2, 3, 3, 3)}, Direction::neg_z, "top"),
      block({box(0, 0, 1, 1, 3, 2)}, Direction::pos_x, "west"),
      block({box(2, 0, 1, 3, 3, 2)}, Direction::neg_x, "east"),
      block({box(1, 0, 1, 2, 1, 2)}, Direction::pos_y, "south"),
      block({box(1, 2, 1, 2, 3, 2)}, Direction::neg_y, "north")};
  const ValidationReport report = validate_decomposition(solid, blocks);
  EXPECT_TRUE(report.valid) << explain(report);
  EXPECT_NEAR(report.total_block_relative, 26.0 / 27.0, 1e-12);
  EXPECT_NEAR(report.smallest_block_relative, 1.0 / 27.0, 1e-12);
}

TEST(Validate, SeveralComponentsInOneFileAreSeparateBlocks) {
  Decomposition d = cube_in_two();
  const std::vector<BlockInput> one_file = {
      {test::concatenated({d.blocks[0].mesh, d.blocks[1].mesh}), std::nullopt, "all.obj",
       std::nullopt}};
  const ValidationReport report = validate_decomposition(d.solid, one_file);
  EXPECT_TRUE(report.valid) << explain(report);
  ASSERT_EQ(report.block_count, 2);
  EXPECT_EQ(report.blocks[1].input, 0);
  EXPECT_EQ(report.blocks[1].component, 1);
}

TEST(Validate, TwoComponentsOfOneFileThatOverlapAreCaught) {
  const Mesh solid = union_of_boxes({box(0, 0, 0, 3, 1, 1)});
  const std::vector<BlockInput> one_file = {
      {test::concatenated(
           {union_of_boxes({box(0, 0, 0, 2, 1, 1)}), union_of_boxes({box(1, 0, 0, 3, 1, 1)})}),
       Direction::pos_z, "both.obj", std::nullopt}};
  const ValidationReport report = validate_decomposition(solid, one_file);
  EXPECT_EQ(distinct_kinds(report), std::set{FailureKind::overlap}) << explain(report);
  EXPECT_NEAR(report.overlap.total_volume, 1.0, 1e-12);
}

// --- What real decompositions get wrong -------------------------------------------------

/// A 10 x 10 x 5 block with a 0.1 high step on its top at x = 5 whose wall overhangs by
/// `degrees` (its upper edge is pushed out over the lower part).
Mesh block_with_tilted_step(double degrees) {
  Mesh mesh = union_of_boxes({box(0, 0, 0, 10, 10, 5), box(5, 0, 5, 10, 10, 5.1)});
  const double shift = 0.1 * std::tan(degrees * std::numbers::pi / 180.0);
  for (Vec3& p : mesh.vertices) {
    if (p.x() == 5.0 && p.z() == 5.1) p.x() -= shift;
  }
  return mesh;
}

TEST(Validate, SmallFaceOverhangingOneDegreeIsCaughtAndToleratedAtTwo) {
  const Mesh step = block_with_tilted_step(1.0);
  const std::vector<BlockInput> blocks = {{step, Direction::pos_z, "step", std::nullopt}};
  const ValidationReport strict = validate_decomposition(step, blocks);
  EXPECT_FALSE(strict.valid);
  ASSERT_EQ(kinds(strict), std::multiset{FailureKind::not_height_field}) << explain(strict);
  const HeightFieldReport& h = strict.blocks[0].height_field;
  EXPECT_NEAR(h.worst_overhang_deg, 1.0, 1e-9);
  EXPECT_EQ(h.violating_faces, 2);
  EXPECT_NEAR(h.violating_area, 10 * 0.1 / std::cos(std::numbers::pi / 180.0), 1e-9);
  EXPECT_LT(h.violating_fraction, 0.005);

  ValidateOptions lenient;
  lenient.angle_tolerance_deg = 2.0;
  const ValidationReport tolerated = validate_decomposition(step, blocks, lenient);
  EXPECT_TRUE(tolerated.valid) << explain(tolerated);

  // A wall overhanging by 42 degrees is beyond a 2 degree tolerance.
  const Mesh steep = block_with_tilted_step(42.0);
  const ValidationReport steep_report =
      validate_decomposition(steep, {{steep, Direction::pos_z, "steep", std::nullopt}}, lenient);
  EXPECT_EQ(kinds(steep_report), std::multiset{FailureKind::not_height_field});
  EXPECT_NEAR(steep_report.blocks[0].height_field.worst_overhang_deg, 42.0, 1e-9);
}

TEST(Validate, LipFacingStraightDownAboveTheBaseIsCaught) {
  // A lip 0.5 wide and 1 high sticks out of the +x side near the top.
  const Mesh lipped = union_of_boxes({box(0, 0, 0, 10, 10, 5), box(10, 0, 4, 10.5, 10, 5)});
  const ValidationReport report =
      validate_decomposition(lipped, {{lipped, Direction::pos_z, "lip", std::nullopt}});
  ASSERT_EQ(kinds(report), std::multiset{FailureKind::not_height_field}) << explain(report);
  const HeightFieldReport& h = report.blocks[0].height_field;
  EXPECT_EQ(h.worst_overhang_deg, 90.0);
  EXPECT_EQ(h.violating_area, 5.0);
  // Along +x (or +-y) it is a height field: inference finds a direction without violations.
  EXPECT_TRUE(infer_direction(lipped, 1e-9, 0.0).ok());
}

TEST(Validate, DuplicateVerticesKeptApartMakeTheBlockOpen) {
  Decomposition d = cube_in_two();
  Mesh& upper = d.blocks[1].mesh;
  // One face gets its own copy of a vertex, one ulp away: the mesh is open there.
  const int v = upper.faces[0][0];
  Vec3 copy = upper.vertices[v];
  copy.x() = std::nextafter(copy.x(), 10.0);
  upper.vertices.push_back(copy);
  upper.faces[0][0] = static_cast<int>(upper.vertices.size()) - 1;
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_EQ(kinds(report), std::multiset{FailureKind::open}) << explain(report);
  // The face's two edges at the copy, and the two edges it no longer shares.
  EXPECT_EQ(report.blocks[1].topology.boundary_edges, 4);
  EXPECT_EQ(report.overlap_skipped_blocks, 1);
}

TEST(Validate, ExactDuplicatesOfASoupAreMerged) {
  Decomposition d = cube_in_two();
  for (BlockInput& b : d.blocks) b.mesh = soup_of(b.mesh);
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_TRUE(report.valid) << explain(report);
  EXPECT_EQ(report.blocks[0].topology.vertices, 8);
}

TEST(Validate, TouchingBlocksInOneSoupAreGluedIntoANonManifoldBlock) {
  // A soup cannot tell two touching blocks apart: the shared square's edges get four faces.
  const Decomposition d = cube_in_two();
  const std::vector<BlockInput> one_soup = {
      {soup_of(test::concatenated({d.blocks[0].mesh, d.blocks[1].mesh})), Direction::pos_z,
       "all.stl", std::nullopt}};
  const ValidationReport report = validate_decomposition(d.solid, one_soup);
  ASSERT_EQ(report.block_count, 1);
  EXPECT_TRUE(distinct_kinds(report).count(FailureKind::non_manifold)) << explain(report);
}

TEST(Validate, SheetsSharingAnEdgeAreNonManifold) {
  // Each block is two boxes meeting along a vertical edge: one component, non-manifold.
  const Mesh solid = union_of_boxes({box(0, 0, 0, 2, 2, 1)});
  const std::vector<BlockInput> blocks = {
      {welded({union_of_boxes({box(0, 0, 0, 1, 1, 1)}), union_of_boxes({box(1, 1, 0, 2, 2, 1)})}),
       Direction::pos_z, "diagonal", std::nullopt},
      {welded({union_of_boxes({box(1, 0, 0, 2, 1, 1)}), union_of_boxes({box(0, 1, 0, 1, 2, 1)})}),
       Direction::pos_z, "antidiagonal", std::nullopt}};
  const ValidationReport report = validate_decomposition(solid, blocks);
  EXPECT_EQ(kinds(report), (std::multiset{FailureKind::non_manifold, FailureKind::non_manifold}))
      << explain(report);
  ASSERT_EQ(report.block_count, 2);
  EXPECT_EQ(report.blocks[0].topology.non_manifold_edges, 1);
  EXPECT_EQ(report.blocks[0].topology.non_manifold_vertices, 2);
}

TEST(Validate, SelfIntersectingAndInwardBlocksAreReported) {
  Mesh folded = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  for (Vec3& p : folded.vertices) {
    if (p == Vec3(1, 1, 1)) p = Vec3(1, 1, -0.5);  // pulled through the bottom
  }
  const TopologyReport folded_report = check_topology(folded);
  EXPECT_TRUE(folded_report.closed() && folded_report.manifold());
  EXPECT_TRUE(folded_report.self_intersection_checked);
  EXPECT_GT(folded_report.self_intersecting_pairs, 0);
  EXPECT_FALSE(folded_report.ok());

  Mesh inward = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  for (Triangle& t : inward.faces) std::swap(t[1], t[2]);
  const TopologyReport inward_report = check_topology(inward);
  EXPECT_TRUE(inward_report.consistently_oriented());
  EXPECT_FALSE(inward_report.outward());
  EXPECT_DOUBLE_EQ(inward_report.volume, -1.0);

  Mesh flipped_one = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  std::swap(flipped_one.faces[0][1], flipped_one.faces[0][2]);
  EXPECT_EQ(check_topology(flipped_one).misoriented_edges, 3);

  Mesh sliver = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  sliver.vertices.push_back(Vec3(0.5, 0, 0));
  sliver.faces.push_back({0, 0, 1});
  EXPECT_GE(check_topology(sliver).degenerate_faces, 1);

  const Mesh solid = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  // Through the validator, each defect is a failure of its own kind for that block.
  for (const auto& [defective, kind] : {std::pair{folded, FailureKind::self_intersecting},
                                        std::pair{flipped_one, FailureKind::misoriented},
                                        std::pair{sliver, FailureKind::degenerate_faces}}) {
    const ValidationReport r =
        validate_decomposition(solid, {{defective, Direction::pos_z, "bad", std::nullopt}});
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(distinct_kinds(r).count(kind)) << to_string(kind) << "\n" << explain(r);
    EXPECT_EQ(r.overlap_skipped_blocks, 1);
  }
  const ValidationReport report =
      validate_decomposition(solid, {{inward, Direction::pos_z, "inward", std::nullopt}});
  // Its top now faces down, so it is not a height field either.
  EXPECT_EQ(kinds(report), (std::multiset{FailureKind::inward, FailureKind::not_height_field}))
      << explain(report);
}

// --- Individual checks and tolerances ----------------------------------------------------

TEST(HeightField, BoxIsAHeightFieldInEveryDirection) {
  const Mesh cube = union_of_boxes({box(1, 2, 3, 4, 6, 8)});
  for (Direction d : all_directions) {
    const HeightFieldReport h = check_height_field(cube, d, 0.0, 0.0);
    EXPECT_TRUE(h.ok()) << to_string(d);
    const double expected_base =
        sign_of(d) > 0 ? Vec3(1, 2, 3)[axis_of(d)] : Vec3(4, 6, 8)[axis_of(d)];
    EXPECT_EQ(h.base, expected_base);
    EXPECT_DOUBLE_EQ(h.area, 2 * (3 * 4 + 4 * 5 + 3 * 5));
  }
  // The largest base wins: the 4 x 5 faces are across x.
  EXPECT_EQ(infer_direction(cube, 0.0, 0.0).direction, Direction::pos_x);
}

TEST(HeightField, InferencePrefersTheLargestBase) {
  const Mesh foot = l_shape_in_two().blocks[0].mesh;
  const HeightFieldReport inferred = infer_direction(foot, 1e-9, 0.0);
  EXPECT_TRUE(inferred.ok());
  EXPECT_EQ(inferred.direction, Direction::pos_y);  // base 2.5 beats +z (2) and +x (1.5)
  EXPECT_EQ(inferred.base_area, 2.5);
  // No direction is valid for a block with overhangs on both sides along every axis:
  // the least violating one is reported.
  const Mesh cross =
      union_of_boxes({box(0, 1, 1, 3, 2, 2), box(1, 0, 1, 2, 3, 2), box(1, 1, 0, 2, 2, 3)});
  const HeightFieldReport least = infer_direction(cross, 1e-9, 0.0);
  EXPECT_FALSE(least.ok());
  EXPECT_GT(least.violating_area, 0.0);
}

TEST(HeightField, PlaneToleranceDecidesNearlyFlatBases) {
  Mesh cube = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  for (Vec3& p : cube.vertices) {
    if (p == Vec3(1, 1, 0)) p.z() = 1e-12;  // a bottom corner lifted by 1e-12
  }
  EXPECT_TRUE(check_height_field(cube, Direction::pos_z, 1e-9, 0.0).ok());
  const HeightFieldReport strict = check_height_field(cube, Direction::pos_z, 0.0, 0.0);
  EXPECT_FALSE(strict.ok());
  EXPECT_GT(strict.violating_faces, 0);
}

TEST(HeightField, PlaneToleranceDecidesNearlyVerticalWalls) {
  Mesh cube = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  for (Vec3& p : cube.vertices) {
    if (p.x() == 1.0 && p.z() == 1.0) p.x() = 1.0 + 1e-13;  // the +x wall leans out by 1e-13
  }
  EXPECT_TRUE(check_height_field(cube, Direction::pos_z, 1e-9, 0.0).ok());
  const HeightFieldReport strict = check_height_field(cube, Direction::pos_z, 0.0, 0.0);
  EXPECT_EQ(strict.violating_faces, 2);
  EXPECT_LT(strict.worst_overhang_deg, 1e-9);
}

TEST(HeightField, DeclaredBaseIsEnforcedBothWays) {
  const Mesh slab = union_of_boxes({box(0, 0, 1, 2, 2, 2)});
  EXPECT_TRUE(check_height_field(slab, Direction::pos_z, 1e-9, 0.0, 1.0).ok());
  // Base declared above the block's bottom: the bottom lies below it (and, facing down out
  // of the base plane, violates too).
  const HeightFieldReport above = check_height_field(slab, Direction::pos_z, 1e-9, 0.0, 1.5);
  EXPECT_EQ(above.below_base_vertices, 4);
  EXPECT_DOUBLE_EQ(above.max_below_base, 0.5);
  EXPECT_EQ(above.violating_area, 4.0);
  // Base declared below it: the bottom faces down without being in the base plane.
  const HeightFieldReport below = check_height_field(slab, Direction::pos_z, 1e-9, 0.0, 0.5);
  EXPECT_EQ(below.below_base_vertices, 0);
  EXPECT_EQ(below.violating_area, 4.0);
  // For -z the base is the top: a declared base coordinate is a z value there too.
  EXPECT_TRUE(check_height_field(slab, Direction::neg_z, 1e-9, 0.0, 2.0).ok());

  Decomposition d = cube_in_two();
  d.blocks[0].base = 0.0;
  d.blocks[1].base = 2.5;  // wrong: the upper block's top is at 2
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  EXPECT_EQ(kinds(report), std::multiset{FailureKind::not_height_field}) << explain(report);
  d.blocks[1].base = 1.5;
  EXPECT_EQ(kinds(validate_decomposition(d.solid, d.blocks)),
            (std::multiset{FailureKind::not_height_field, FailureKind::below_base}));
}

TEST(Overlap, TouchingBlocksHaveZeroOverlap) {
  const Mesh a = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  for (const Box& other : {box(1, 0, 0, 2, 1, 1), box(1, 0.5, 0.5, 2, 2, 2), box(1, 1, 0, 2, 2, 1),
                           box(1, 1, 1, 2, 2, 2), box(0, 0, 1, 1, 1, 3)}) {
    const OverlapVolume v = intersection_volume(a, union_of_boxes({other}));
    EXPECT_TRUE(v.computed);
    EXPECT_EQ(v.volume, 0.0);
  }
  // Exact geometry, exact volumes.
  EXPECT_EQ(intersection_volume(a, a).volume, 1.0);
  EXPECT_EQ(intersection_volume(a, union_of_boxes({box(0.5, 0, 0, 2, 1, 1)})).volume, 0.5);
  EXPECT_EQ(intersection_volume(a, union_of_boxes({box(0, 0, 0, 0.5, 1, 1)})).volume, 0.5);
}

// CGAL's corefinement crashes (release builds) or loops on inputs that are no closed,
// self-intersection-free 2-manifold; such a pair is reported as not computed instead.
TEST(Overlap, APairThatCorefinementCannotTakeIsNotComputed) {
  const Mesh a = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  Mesh folded = a;
  const auto top = std::max_element(folded.vertices.begin(), folded.vertices.end(),
                                    [](const Vec3& p, const Vec3& q) { return p.sum() < q.sum(); });
  *top = Vec3(0.4, 0.3, -0.5);  // the top corner pushed through the bottom
  const OverlapVolume v =
      corefined_intersection_volume(folded, union_of_boxes({box(0.5, 0, 0, 2, 1, 1)}));
  EXPECT_FALSE(v.computed);
}

TEST(Overlap, NonManifoldIntersectionIsMeasuredAnotherWay) {
  // Two L-shaped slabs whose intersection is two unit squares meeting along an edge.
  const Mesh a = union_of_boxes({box(0, 0, 0, 1, 2, 1), box(1, 1, 0, 2, 2, 1)});
  const Mesh b = union_of_boxes({box(0, 0, 0, 2, 1, 1), box(1, 1, 0, 2, 2, 1)});
  const OverlapVolume v = intersection_volume(a, b);
  EXPECT_TRUE(v.computed);
  EXPECT_NEAR(v.volume, 2.0, 1e-12);
}

// Blocks whose intersection, both differences and union all have two unit cubes meeting along
// an edge (each in its own square of 2 x 2 cells, z in [0, 1]), so that CGAL can produce none
// of the four booleans as a manifold. A thin slab above, in both, gives them the same bounding
// box (clipping to the common box changes neither), and posts of one or the other join each
// block's cells to it. Exact overlap: 4 cubes and the slab.
struct UnmeasurablePair {
  Mesh a, b;
  double overlap;
};

UnmeasurablePair unmeasurable_pair() {
  const auto cell = [](double x0, double y0) { return box(x0, y0, 0, x0 + 1, y0 + 1, 1); };
  const auto post = [](double x0, double y0) { return box(x0, y0, 1, x0 + 1, y0 + 1, 3); };
  const Box slab = box(-1, -1, 3, 13, 3, 3.5);
  std::vector<Box> a = {slab, post(0, 1), post(3, 0), post(6, 1), post(9, 0)};
  std::vector<Box> b = {slab, post(1, 0), post(3, 1), post(6, 0), post(10, 1)};
  for (const Box& c : {cell(0, 0), cell(0, 1), cell(1, 1)}) a.push_back(c);  // both: (0,0), (1,1)
  for (const Box& c : {cell(0, 0), cell(1, 0), cell(1, 1)}) b.push_back(c);
  for (const Box& c : {cell(3, 0), cell(3, 1), cell(4, 1)}) a.push_back(c);  // A \ B: (3,0), (4,1)
  b.push_back(cell(3, 1));
  a.push_back(cell(6, 1));  // B \ A: (6,0), (7,1)
  for (const Box& c : {cell(6, 0), cell(6, 1), cell(7, 1)}) b.push_back(c);
  a.push_back(cell(9, 0));  // A u B: (9,0), (10,1)
  b.push_back(cell(10, 1));
  return {union_of_boxes(a), union_of_boxes(b), 4.0 + 14 * 4 * 0.5};
}

TEST(Overlap, APairNoBooleanCanMeasureIsBoundedInstead) {
  const UnmeasurablePair pair = unmeasurable_pair();
  ASSERT_TRUE(check_solid(pair.a).usable());
  ASSERT_TRUE(check_solid(pair.b).usable());
  EXPECT_FALSE(corefined_intersection_volume(pair.a, pair.b).computed);
  const OverlapReport report = check_overlaps({pair.a, pair.b});
  EXPECT_EQ(report.pairs_not_computed, 1);
  EXPECT_EQ(report.pairs_bounded, 1);
  ASSERT_EQ(report.pairs.size(), 1u);
  EXPECT_TRUE(report.pairs[0].overlap.upper_bound);
  EXPECT_GE(report.total_volume, pair.overlap);
  EXPECT_LT(report.total_volume, pair.overlap * (1 + 1e-6));
}

TEST(Validate, AnOverlapNoBooleanCanMeasureFailsByItsBound) {
  const UnmeasurablePair pair = unmeasurable_pair();
  const Mesh solid = union_of_boxes({box(-1, -1, 0, 13, 3, 3.5)});
  const ValidationReport report =
      validate_decomposition(solid, {{pair.a, Direction::neg_z, "a.obj", std::nullopt},
                                     {pair.b, Direction::neg_z, "b.obj", std::nullopt}});
  EXPECT_EQ(report.overlap.pairs_not_computed, 1);
  EXPECT_EQ(distinct_kinds(report).count(FailureKind::overlap_not_computed), 0u);
  const auto overlap =
      std::find_if(report.failures.begin(), report.failures.end(),
                   [](const Failure& f) { return f.kind == FailureKind::overlap; });
  ASSERT_NE(overlap, report.failures.end()) << explain(report);
  EXPECT_NE(overlap->message.find("may overlap block 1 by a volume of up to 32"), std::string::npos)
      << overlap->message;
}

TEST(Overlap, ContactFacesAFewUlpsApartAreSnappedTogether) {
  // The upper box's bottom sits 2 ulps below the lower box's top, as after a rotation round
  // trip: an exact sliver of overlap, measured as none once coordinates are snapped.
  const double top = 1.0;
  const double bottom = std::nextafter(std::nextafter(top, 0.0), 0.0);
  const std::vector<Mesh> blocks = {union_of_boxes({box(0, 0, 0, 1, 1, top)}),
                                    union_of_boxes({box(0, 0, bottom, 1, 1, 2)})};
  const OverlapReport exact = check_overlaps(blocks);
  EXPECT_EQ(exact.pairs_tested, 1);
  EXPECT_GT(exact.total_volume, 0.0);
  EXPECT_LT(exact.total_volume, 1e-15);
  EXPECT_EQ(check_overlaps(blocks, 1e-9).total_volume, 0.0);
  // Snapping never hides a real overlap.
  const std::vector<Mesh> overlapping = {union_of_boxes({box(0, 0, 0, 1, 1, 1)}),
                                         union_of_boxes({box(0, 0, 1 - 1e-6, 1, 1, 2)})};
  EXPECT_NEAR(check_overlaps(overlapping, 1e-9).total_volume, 1e-6, 1e-15);
}

TEST(Overlap, PairsProvenDisjointAsGivenAreNotSnappedIntoAnOverlap) {
  // A slab thinner than the snap distance touches an L-shaped block: snapping would flatten
  // the slab (so it is kept as given) and pull the L's contact face 5e-4 into it. As given,
  // the planes x = 1 and z = 1 separate them exactly.
  const std::vector<Mesh> blocks = {union_of_boxes({box(0.9995, 0, 0, 1, 1, 1)}),
                                    union_of_boxes({box(1, 0, 0, 2, 1, 1), box(0, 0, 1, 2, 1, 2)})};
  const OverlapReport report = check_overlaps(blocks, 1e-3);
  EXPECT_EQ(report.pairs_tested, 1);
  EXPECT_EQ(report.total_volume, 0.0);
  EXPECT_TRUE(report.pairs.empty());
}

TEST(Overlap, ABlockSnappedIsNeverMeasuredAgainstOneAsGiven) {
  // Block 0's thin slab (2e-4 thick) collapses when coordinates are snapped at 1e-3, so it is
  // measured as given; the slab's side at x = 0.9996 would pull block 1's contact face, at
  // 1 less one ulp, 4e-4 into block 0. As given, the two overlap by a slab one ulp thick.
  const std::vector<Mesh> blocks = {
      union_of_boxes({box(0, 0, 0, 1, 1, 1), box(0, 0, 1, 0.9996, 1, 1.0002)}),
      union_of_boxes({box(std::nextafter(1.0, 0.0), 0, 0, 2, 1, 1)})};
  const OverlapReport report = check_overlaps(blocks, 1e-3);
  EXPECT_EQ(report.pairs_tested, 1);
  EXPECT_EQ(report.pairs_not_computed, 0);
  EXPECT_GT(report.total_volume, 0.0);
  EXPECT_LT(report.total_volume, 1e-15);
}

TEST(Overlap, ABlockFoldedInItsFrameIsMeasuredAsWritten) {
  // Block 1 as its file holds it overlaps block 0 by 0.5; in the frame the overlaps are
  // checked in, rounding folded it (here: a corner pushed through the opposite face, far
  // beyond any weld), so corefinement cannot take it there.
  const std::vector<Mesh> written = {union_of_boxes({box(0, 0, 0, 1, 1, 1)}),
                                     union_of_boxes({box(0.5, 0, 0, 1.5, 1, 1)})};
  std::vector<Mesh> folded = written;
  Mesh& fold = folded[1];
  const auto corner = std::find(fold.vertices.begin(), fold.vertices.end(), Vec3(1.5, 1, 1));
  ASSERT_NE(corner, fold.vertices.end());
  *corner = Vec3(1.5, 1, -0.5);
  ASSERT_FALSE(check_solid(fold).usable());
  const OverlapReport in_frame = check_overlaps(folded);
  EXPECT_EQ(in_frame.pairs_not_computed, 1);
  const OverlapReport as_written = check_overlaps(folded, 0.0, 0.0, written);
  EXPECT_EQ(as_written.pairs_not_computed, 0);
  EXPECT_NEAR(as_written.total_volume, 0.5, 1e-12);
}

TEST(Overlap, OnlyPairsWithOverlappingBoxesAreMeasured) {
  const std::vector<Mesh> blocks = {union_of_boxes({box(0, 0, 0, 1, 1, 1)}),
                                    union_of_boxes({box(1, 0, 0, 2, 1, 1)}),
                                    union_of_boxes({box(0.5, 0, 0, 1.5, 1, 0.5)})};
  const OverlapReport report = check_overlaps(blocks);
  EXPECT_EQ(report.pairs_tested, 2);
  ASSERT_EQ(report.pairs.size(), 2u);
  EXPECT_EQ(report.pairs[0].first, 0);
  EXPECT_EQ(report.pairs[0].second, 2);
  EXPECT_DOUBLE_EQ(report.total_volume, 0.5);
}

TEST(Overlap, TheVolumeDoesNotDependOnHowTheFacesAreTriangulated) {
  // The same cube triangulated three ways (its faces split at x = 0.8, at y = 0.7, or not),
  // each against a rotated cube. CGAL triangulates the intersection after the input (and after
  // memory addresses: the thread count), and a sum in doubles differs with the triangulation
  // in its last digits; the exact volume does not.
  const Mesh rotated =
      test::transformed(union_of_boxes({box(0, 0, 0, 1, 1, 1)}), rotation(Vec3(1, 2, 3), 37.0));
  const std::vector<Mesh> cubes = {
      union_of_boxes({box(0.3, 0.3, 0.3, 1.3, 1.3, 1.3)}),
      union_of_boxes({box(0.3, 0.3, 0.3, 0.8, 1.3, 1.3), box(0.8, 0.3, 0.3, 1.3, 1.3, 1.3)}),
      union_of_boxes({box(0.3, 0.3, 0.3, 1.3, 0.7, 1.3), box(0.3, 0.7, 0.3, 1.3, 1.3, 1.3)})};
  ASSERT_NE(cubes[0].faces.size(), cubes[1].faces.size());
  const OverlapVolume reference = corefined_intersection_volume(rotated, cubes[0]);
  ASSERT_TRUE(reference.computed);
  EXPECT_GT(reference.volume, 0.05);
  for (const Mesh& cube : {cubes[1], cubes[2]}) {
    const OverlapVolume v = corefined_intersection_volume(rotated, cube);
    EXPECT_TRUE(v.computed);
    EXPECT_EQ(v.volume, reference.volume);
  }
}

TEST(Coverage, DistancesAndUncoveredShare) {
  const Mesh solid = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  const CoverageReport full = check_coverage(solid, {solid}, 1e-9);
  EXPECT_EQ(full.uncovered_samples, 0);
  EXPECT_EQ(full.max_distance, 0.0);
  EXPECT_EQ(full.samples, 8 + 12 + 20000);
  // Half the cube: the top face and the upper halves of the sides are uncovered.
  const CoverageReport half =
      check_coverage(solid, {union_of_boxes({box(0, 0, 0, 1, 1, 0.5)})}, 1e-9);
  EXPECT_NEAR(half.uncovered_fraction, 3.0 / 6.0, 0.02);
  EXPECT_NEAR(half.max_distance, 0.5, 1e-12);
  EXPECT_NEAR(half.max_distance_relative, 0.5 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(check_coverage(solid, {}, 1e-9).uncovered_samples, full.samples);
  // Where: the first uncovered samples, all above the half kept.
  EXPECT_TRUE(full.uncovered_points.empty());
  ASSERT_EQ(half.uncovered_points.size(), CoverageReport::max_points_kept);
  for (const Vec3& p : half.uncovered_points) EXPECT_GT(p.z(), 0.5);
}

TEST(Containment, OutsideShareAndDistance) {
  const Mesh solid = union_of_boxes({box(0, 0, 0, 1, 1, 1)});
  const ContainmentReport inside =
      check_containment(solid, {union_of_boxes({box(0.2, 0.2, 0.2, 0.8, 0.8, 0.8)})}, 1e-9);
  EXPECT_EQ(inside.outside_samples, 0);
  const ContainmentReport poking =
      check_containment(solid, {union_of_boxes({box(0, 0, 0, 1, 1, 2)})}, 1e-9);
  ASSERT_EQ(poking.blocks.size(), 1u);
  EXPECT_GT(poking.outside_samples, 0);
  EXPECT_NEAR(poking.max_distance, 1.0, 1e-12);
  // Upper half of the sides and the top lie outside: 5 of 10 unit squares.
  EXPECT_NEAR(poking.outside_fraction, 0.5, 0.02);
}

/// `model` cut exactly into the part inside `corner` and the rest (each possibly several
/// components), rounded exactly to doubles. The rest's bounding box contains the corner's:
/// the overlap check has a pair to measure.
std::vector<BlockInput> corner_and_rest(const Mesh& model, const Box& corner) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  const cgal::ExactMesh solid = cgal::to_surface_mesh<cgal::ExactMesh>(model);
  cgal::ExactMesh inside = solid;
  PMP::clip(inside,
            cgal::Epeck::Iso_cuboid_3(corner.lo.x(), corner.lo.y(), corner.lo.z(), corner.hi.x(),
                                      corner.hi.y(), corner.hi.z()),
            CGAL::parameters::clip_volume(true));
  cgal::ExactMesh copy = solid;
  cgal::ExactMesh corner_mesh = cgal::to_surface_mesh<cgal::ExactMesh>(union_of_boxes({corner}));
  cgal::ExactMesh rest;
  EXPECT_TRUE(PMP::corefine_and_compute_difference(copy, corner_mesh, rest));
  return {{cgal::from_surface_mesh(inside), std::nullopt, "corner", std::nullopt},
          {cgal::from_surface_mesh(rest), std::nullopt, "rest", std::nullopt}};
}

TEST(Validate, SharedModelCutInTwo) {
  const auto models = test::shared_models_dir();
  if (!models) GTEST_SKIP() << "shared models folder not found (set HFB_MODELS_DIR)";
  const Mesh model = load_solid(*models / "moai.obj").mesh;
  const Box b = bounding_box(model);
  const Box corner{b.lo + Vec3(0.4731, -0.1, 0.5123).cwiseProduct(b.extent()),
                   b.hi + 0.1 * b.extent()};
  std::vector<BlockInput> blocks = corner_and_rest(model, corner);
  const ValidationReport report = validate_decomposition(model, blocks);
  // The pieces are no height fields, but they touch without overlap, cover the surface
  // exactly and stay inside.
  EXPECT_EQ(distinct_kinds(report), std::set{FailureKind::not_height_field}) << explain(report);
  EXPECT_GE(report.overlap.pairs_tested, 1);
  EXPECT_EQ(report.overlap.total_volume, 0.0);
  EXPECT_EQ(report.coverage.uncovered_samples, 0);
  EXPECT_EQ(report.containment.outside_samples, 0);
  EXPECT_NEAR(report.total_block_relative, 1.0, 1e-9);

  // The same stored in a rotated frame and validated with the rotation.
  const Eigen::Matrix3d to_milling = rotation(Vec3(2, -1, 3), 23.0);
  for (BlockInput& block : blocks)
    block.mesh = test::transformed(block.mesh, to_milling.transpose());
  const ValidationReport rotated = validate_decomposition(
      test::transformed(model, to_milling.transpose()), blocks, {}, to_milling);
  EXPECT_EQ(distinct_kinds(rotated), std::set{FailureKind::not_height_field}) << explain(rotated);
  EXPECT_EQ(rotated.overlap.total_volume, 0.0);
  EXPECT_EQ(rotated.coverage.uncovered_samples, 0);
}

TEST(Validate, ResultDoesNotDependOnTheThreadCount) {
  Decomposition d = mushroom_in_three();
  d.blocks[1].mesh = union_of_boxes({box(0, 0, 2, 1.2, 3, 3.1)});  // overlaps and pokes out
  std::string one_thread;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = to_json(validate_decomposition(d.solid, d.blocks));
  }
  EXPECT_EQ(to_json(validate_decomposition(d.solid, d.blocks)), one_thread);
}

TEST(Validate, ReportsAsTextAndJson) {
  Decomposition d = mushroom_in_three();
  d.blocks[0].direction = Direction::pos_z;
  const ValidationReport report = validate_decomposition(d.solid, d.blocks);
  const std::string text = to_text(report);
  EXPECT_NE(text.find("verdict: INVALID"), std::string::npos) << text;
  EXPECT_NE(text.find("not a height field along +z"), std::string::npos) << text;
  const nlohmann::json json = nlohmann::json::parse(to_json(report));
  EXPECT_FALSE(json["valid"].get<bool>());
  ASSERT_EQ(json["failures"].size(), 1u);
  EXPECT_EQ(json["failures"][0]["kind"], "not_height_field");
  EXPECT_EQ(json["failures"][0]["block"], 0);
  EXPECT_EQ(json["blocks"].size(), 3u);
  EXPECT_EQ(json["blocks"][0]["height_field"]["violating_area"].get<double>(), 2.0);
  EXPECT_NE(to_text(validate_decomposition(cube_in_two().solid, cube_in_two().blocks))
                .find("verdict: VALID"),
            std::string::npos);
}

TEST(Validate, RejectsUnusableSolidsRotationsAndOptions) {
  const Decomposition d = cube_in_two();
  Mesh open = d.solid;
  open.faces.pop_back();
  EXPECT_THROW(validate_decomposition(open, d.blocks), InputError);
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 1) = 0.1;
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks, {}, shear), InputError);
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks, {}, -Eigen::Matrix3d::Identity()),
               InputError);
  ValidateOptions bad;
  bad.angle_tolerance_deg = 90.0;
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks, bad), UsageError);
  bad = {};
  bad.coverage_samples = -1;
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks, bad), UsageError);
}

TEST(Validate, NoBlocksIsInvalid) {
  const Decomposition d = cube_in_two();
  const ValidationReport report = validate_decomposition(d.solid, {});
  EXPECT_EQ(distinct_kinds(report), (std::set{FailureKind::no_blocks, FailureKind::uncovered}));
  Decomposition with_empty = cube_in_two();
  with_empty.blocks.push_back({Mesh{}, Direction::pos_z, "empty.obj", std::nullopt});
  const ValidationReport empty = validate_decomposition(with_empty.solid, with_empty.blocks);
  ASSERT_EQ(kinds(empty), std::multiset{FailureKind::empty_input});
  EXPECT_NE(empty.failures[0].message.find("empty.obj"), std::string::npos);
}

TEST(Validate, MalformedMeshesAreInputErrors) {
  Decomposition d = cube_in_two();
  d.blocks[0].mesh.vertices[0].x() = std::nan("");
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks), InputError);
  d = cube_in_two();
  d.blocks[1].mesh.faces[0][2] = 99;
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks), InputError);
  d = cube_in_two();
  d.solid.vertices[3].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate_decomposition(d.solid, d.blocks), InputError);
}

}  // namespace
}  // namespace hfb
