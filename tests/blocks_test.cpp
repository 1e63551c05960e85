// The blocks stage: regions, the exact region clipper (volumes against exact expectations,
// coplanar configurations, partitions, determinism) and build_blocks.
#include "hfb/blocks/blocks.hpp"

#include <algorithm>
#include <random>

// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#pragma GCC diagnostic pop
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "hfb/blocks/merge.hpp"
#include "hfb/blocks/region.hpp"
#include "hfb/blocks/region_clip.hpp"
#include "hfb/grow/contacts.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/shapes/shapes.hpp"
#include "hfb/validate/validate.hpp"

#include "support/box_union.hpp"
#include "support/meshes.hpp"
#include "support/support.hpp"

namespace hfb {
namespace {

using test::box;
using test::union_of_boxes;

// Volume of the exact clip, summed in exact arithmetic.
double exact_volume(const ClippedSolid& cut) {
  cgal::Epeck::FT six_volume = 0;
  for (const Triangle& t : cut.mesh.faces) {
    const auto& a = cut.exact_vertices[t[0]];
    const auto& b = cut.exact_vertices[t[1]];
    const auto& c = cut.exact_vertices[t[2]];
    six_volume += CGAL::determinant(a - CGAL::ORIGIN, b - CGAL::ORIGIN, c - CGAL::ORIGIN);
  }
  return CGAL::to_double(six_volume / 6);
}

// The region's volume, from its box partition.
double region_volume(const Region& region) {
  double volume = 0.0;
  for (const Box& b : region.box_partition()) volume += b.volume();
  return volume;
}

// ---------------------------------------------------------------------------------------
// Region

TEST(Region, WholeBoxAndEmptyRegion) {
  const Box b = box(0, 0, 0, 2, 3, 4);
  const Region whole(b, {box(5, 5, 5, 6, 6, 6), box(2, 0, 0, 3, 3, 4)});  // disjoint, touching
  EXPECT_TRUE(whole.is_box());
  EXPECT_FALSE(whole.empty());
  EXPECT_EQ(whole.box_partition(), std::vector<Box>{b});
  const Region none(b, {box(-1, -1, -1, 1, 4, 5), box(1, -1, -1, 3, 4, 5)});
  EXPECT_TRUE(none.empty());
  EXPECT_FALSE(none.is_box());
  EXPECT_TRUE(none.box_partition().empty());
}

TEST(Region, CellsAreOutsideExactlyWhereARemovedBoxIs) {
  const Region region(box(0, 0, 0, 4, 4, 4), {box(1, 1, -1, 3, 3, 5), box(3, 3, 3, 5, 5, 5)});
  ASSERT_EQ(region.planes()[0], (std::vector<double>{0, 1, 3, 4}));
  ASSERT_EQ(region.planes()[2], (std::vector<double>{0, 3, 4}));
  EXPECT_FALSE(region.inside(1, 1, 0));  // the hole through the middle
  EXPECT_FALSE(region.inside(2, 2, 1));  // the corner box
  EXPECT_TRUE(region.inside(2, 2, 0));
  EXPECT_TRUE(region.inside(0, 0, 1));
  EXPECT_FALSE(region.inside(-1, 0, 0));
  EXPECT_FALSE(region.inside(0, 3, 0));
}

TEST(Region, UnionOfCellsHoldsExactlyThoseCells) {
  const std::vector<Box> cells = {box(0, 0, 0, 1, 1, 1), box(1, 0, 0, 3, 1, 1),
                                  box(0, 1, 0, 1, 2, 1)};
  const std::optional<Region> region = Region::union_of(cells, 100);
  ASSERT_TRUE(region.has_value());
  EXPECT_EQ(region->box(), box(0, 0, 0, 3, 2, 1));
  ASSERT_EQ(region->planes()[0], (std::vector<double>{0, 1, 3}));
  ASSERT_EQ(region->planes()[1], (std::vector<double>{0, 1, 2}));
  EXPECT_TRUE(region->inside(0, 0, 0));
  EXPECT_TRUE(region->inside(1, 0, 0));
  EXPECT_TRUE(region->inside(0, 1, 0));
  EXPECT_FALSE(region->inside(1, 1, 0));  // the notch no cell holds
  EXPECT_DOUBLE_EQ(region_volume(*region), 4.0);
  EXPECT_FALSE(Region::union_of(cells, 3).has_value());  // its grid has 4 cells
}

// Random regions on an integer lattice: the partition's boxes are disjoint, lie in the
// region, and cover every unit cell of it.
TEST(Region, PartitionTilesTheRegion) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> coordinate(0, 6);
  const auto random_box = [&] {
    Vec3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      int x = coordinate(random), y = coordinate(random);
      if (x == y) ++y;
      lo[a] = std::min(x, y);
      hi[a] = std::max(x, y);
    }
    return Box{lo, hi};
  };
  for (int trial = 0; trial < 40; ++trial) {
    const Box b = random_box();
    std::vector<Box> removed;
    for (int r = 0; r < trial % 4; ++r) removed.push_back(random_box());
    const Region region(b, removed);
    const std::vector<Box> parts = region.box_partition();
    for (std::size_t i = 0; i < parts.size(); ++i) {
      for (std::size_t j = i + 1; j < parts.size(); ++j)
        EXPECT_FALSE(parts[i].overlaps_interior(parts[j])) << "trial " << trial;
    }
    int cells = 0;
    for (double x = b.lo.x() + 0.5; x < b.hi.x(); ++x) {
      for (double y = b.lo.y() + 0.5; y < b.hi.y(); ++y) {
        for (double z = b.lo.z() + 0.5; z < b.hi.z(); ++z) {
          const Vec3 p(x, y, z);
          const bool in = std::none_of(removed.begin(), removed.end(),
                                       [&](const Box& r) { return r.contains(p); });
          const int covering = static_cast<int>(std::count_if(
              parts.begin(), parts.end(), [&](const Box& part) { return part.contains(p); }));
          EXPECT_EQ(covering, in ? 1 : 0) << "trial " << trial;
          cells += in ? 1 : 0;
        }
      }
    }
    EXPECT_DOUBLE_EQ(region_volume(region), cells) << "trial " << trial;
    EXPECT_EQ(region.empty(), cells == 0);
    EXPECT_EQ(region.is_box(), cells == b.volume());
  }
}

// ---------------------------------------------------------------------------------------
// The clipper

std::string describe(const ClipDefects& d) {
  return "boundary edges " + std::to_string(d.boundary_edges) + ", non-manifold edges " +
         std::to_string(d.non_manifold_edges) + ", non-manifold vertices " +
         std::to_string(d.non_manifold_vertices) + ", failed caps " +
         std::to_string(d.failed_caps) + ", degenerate faces " + std::to_string(d.degenerate_faces);
}

// The rounded clip is a proper solid by the mesh stage's own check (closed 2-manifold,
// outward, no zero-area faces, no self-intersections).
void expect_proper_solid(const Mesh& mesh, const std::string& what) {
  const SolidCheck check = check_solid(mesh);
  EXPECT_TRUE(check.usable()) << what << ": " << describe_problems(check);
  EXPECT_GT(signed_volume(mesh), 0.0) << what;
}

ClippedSolid expect_clean_clip(const RegionClipper& clipper, const Region& region,
                               const std::string& what) {
  ClippedSolid cut = clipper.clip(region);
  EXPECT_TRUE(cut.defects.ok()) << what << ": " << describe(cut.defects);
  if (!cut.mesh.empty()) expect_proper_solid(cut.mesh, what);
  return cut;
}

Box intersection(const Box& a, const Box& b) {
  return {a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)};
}

TEST(RegionClip, BoxShapeByBoxesIsTheIntersectionBox) {
  const Mesh solid = shapes::box();  // [0, 2]^3
  const Box shape = box(0, 0, 0, 2, 2, 2);
  const RegionClipper clipper(solid);
  // Crossing, sharing one to three face planes with the shape, inside, containing it.
  for (const Box& b : {box(1, -1, 0.5, 3, 1.5, 3), box(0, 0, 0, 1, 2, 2), box(0.5, 0, -1, 2, 1, 2),
                       box(0, 0, 0, 0.25, 0.25, 0.25), box(0.3, 0.7, 0.1, 1.9, 1.3, 1.7),
                       box(-1, -1, -1, 3, 3, 3), box(1.0 / 3, 0.1, 0.2, 2, 1.0 / 7, 2)}) {
    const std::string what = "box " + std::to_string(b.lo.x()) + " " + std::to_string(b.hi.x());
    const ClippedSolid cut = expect_clean_clip(clipper, Region(b, {}), what);
    EXPECT_NEAR(exact_volume(cut), intersection(b, shape).volume(), 1e-12) << what;
  }
  // Disjoint and touching boxes give nothing.
  EXPECT_TRUE(clipper.clip(Region(box(3, 3, 3, 4, 4, 4), {})).mesh.empty());
  EXPECT_TRUE(clipper.clip(Region(box(2, 0, 0, 3, 2, 2), {})).mesh.empty());
}

TEST(RegionClip, BoxShapeByRegionIsTheRegionInsideTheShape) {
  const Mesh solid = shapes::box();
  const RegionClipper clipper(solid);
  // A region reaching past the shape on two sides, with a hole through it, a removed corner
  // coplanar with the shape's top, and a removed slab touching the shape's side.
  const Region region(
      box(-1, 0.5, 0.5, 1.5, 3, 3),
      {box(0.2, 1, 0, 0.8, 1.6, 4), box(1, 2, 2, 2, 4, 4), box(-2, 0, 1.2, 0, 4, 1.4)});
  const ClippedSolid cut = expect_clean_clip(clipper, region, "region");
  const Region inside(intersection(region.box(), box(0, 0, 0, 2, 2, 2)),
                      {box(0.2, 1, 0, 0.8, 1.6, 4), box(1, 2, 2, 2, 4, 4)});
  EXPECT_NEAR(exact_volume(cut), region_volume(inside), 1e-12);
}

// The spiky cube (side 2 centred at the origin, spikes of base 1.2 and height 1 on every face)
// cut in its face planes: the cut planes are coplanar with its faces, the caps meet its
// spikes' bases.
TEST(RegionClip, SpikyCubeCutInItsFacePlanes) {
  const Mesh solid = shapes::spiky_cube();
  const RegionClipper clipper(solid);
  const double spike = 1.2 * 1.2 / 3;
  const ClippedSolid half =
      expect_clean_clip(clipper, Region(box(-2, -2, -2, 0, 2, 2), {}), "half");
  EXPECT_NEAR(exact_volume(half), 4 + spike + 4 * spike / 2, 1e-12);
  const ClippedSolid tip = expect_clean_clip(clipper, Region(box(1, -2, -2, 2, 2, 2), {}), "spike");
  EXPECT_NEAR(exact_volume(tip), spike, 1e-12);
  const ClippedSolid core =
      expect_clean_clip(clipper, Region(box(-1, -1, -1, 1, 1, 1), {}), "core");
  EXPECT_NEAR(exact_volume(core), 8, 1e-12);
  // The cube minus its core: the six spikes, each its own piece.
  const ClippedSolid shell = expect_clean_clip(
      clipper, Region(box(-2, -2, -2, 2, 2, 2), {box(-1, -1, -1, 1, 1, 1)}), "spikes");
  EXPECT_NEAR(exact_volume(shell), 6 * spike, 1e-12);
}

// Cells of a partition of the bounding box (with planes through the shape's faces and
// vertices) clip the shape into pieces whose volumes add up to the shape's.
void expect_partition_adds_up(const Mesh& solid, const std::array<std::vector<double>, 3>& cuts,
                              const std::string& name) {
  const RegionClipper clipper(solid);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < cuts[0].size(); ++i) {
    for (std::size_t j = 0; j + 1 < cuts[1].size(); ++j) {
      for (std::size_t k = 0; k + 1 < cuts[2].size(); ++k) {
        const Box cell =
            box(cuts[0][i], cuts[1][j], cuts[2][k], cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]);
        total += exact_volume(expect_clean_clip(clipper, Region(cell, {}), name));
      }
    }
  }
  EXPECT_NEAR(total, signed_volume(solid), 1e-9 * signed_volume(solid)) << name;
}

TEST(RegionClip, PartitionsAddUpToTheSolid) {
  const Mesh mushroom = shapes::mushroom();
  const Box m = bounding_box(mushroom);
  // Through the stem's sides (x, y = +-0.3 or 0.5 +- 0.3) and the cap's underside (z = 1).
  const double stem_lo = 0.5 * (m.lo.x() + m.hi.x()) - 0.3, stem_hi = stem_lo + 0.6;
  expect_partition_adds_up(
      mushroom,
      {{{m.lo.x() - 0.1, stem_lo, 0.5 * (m.lo.x() + m.hi.x()), stem_hi, m.hi.x() + 0.1},
        {m.lo.y() - 0.1, stem_lo - m.lo.x() + m.lo.y(), m.hi.y() + 0.1},
        {m.lo.z() - 0.1, m.lo.z() + 1.0, m.lo.z() + 1.25, m.hi.z() + 0.1}}},
      "mushroom");
  expect_partition_adds_up(shapes::spiky_cube(),
                           {{{-2, -1, -0.3, 0, 0.6, 1, 2}, {-2, -1, 0.1, 1, 2}, {-2, -1, 1, 2}}},
                           "spiky cube");
  expect_partition_adds_up(shapes::torus(),
                           {{{-2, -0.9, 0, 0.35, 2}, {-2, -1e-3, 1e-3, 2}, {-1, 0, 1}}}, "torus");
  expect_partition_adds_up(shapes::blob(), {{{-2, -0.3, 0.1, 2}, {-2, 0.4, 0.5, 2}, {-2, 0.2, 2}}},
                           "blob");
}

TEST(RegionClip, SameRegionSameResult) {
  const Mesh solid = shapes::blob();
  const RegionClipper clipper(solid);
  const Region region(box(-0.5, -0.2, -0.3, 0.9, 1.2, 1.0), {box(0, 0, 0, 0.4, 2, 0.5)});
  const ClippedSolid first = clipper.clip(region);
  const ClippedSolid second = RegionClipper(solid).clip(region);
  EXPECT_EQ(first.mesh.vertices, second.mesh.vertices);
  EXPECT_EQ(first.mesh.faces, second.mesh.faces);
  EXPECT_EQ(first.on_solid, second.on_solid);
}

// ---------------------------------------------------------------------------------------
// build_blocks

std::vector<ResolvedBox> resolved(const std::vector<Box>& boxes, Direction d) {
  std::vector<ResolvedBox> order;
  for (const Box& b : boxes) order.push_back({b, d, static_cast<int>(order.size())});
  return order;
}

TEST(BuildBlocks, DisconnectedRegionsGiveOneBlockPerPiece) {
  // A slab through the torus's axis cuts its ring in two; the box processed before it takes a
  // bite out of one side.
  const Mesh solid = shapes::torus();
  const BlocksResult result = build_blocks(
      solid, resolved({box(-2, 0.5, -1, 2, 2, 1), box(-2, -0.1, -1, 2, 2, 1)}, Direction::pos_z));
  ASSERT_EQ(result.blocks.size(), 3u);  // the bite, then the slab's two pieces
  for (const Block& b : result.blocks) expect_proper_solid(b.mesh, "block");
  EXPECT_EQ(result.blocks[0].order, 0);
  EXPECT_EQ(result.blocks[1].order, 1);
  EXPECT_EQ(result.blocks[2].order, 1);
  EXPECT_LT(result.blocks[1].mesh.vertices[0].x() * result.blocks[2].mesh.vertices[0].x(), 0.0);
}

// A cube with a groove cut into it from its +x face, its bottom edge lying in the plane x = 0
// and ending inside the cube: the solid on the +x side of that plane touches itself along the
// edge, and is one piece around the groove's ends.
Mesh cube_with_groove_to_plane() {
  Mesh prism;
  prism.vertices = {{0, -0.5, 0},      {0, 0.5, 0},       {1.5, -0.5, -0.45},
                    {1.5, 0.5, -0.45}, {1.5, -0.5, 0.45}, {1.5, 0.5, 0.45}};
  prism.faces = {{0, 2, 4}, {1, 5, 3}, {0, 1, 3}, {0, 3, 2},
                 {0, 4, 5}, {0, 5, 1}, {2, 3, 5}, {2, 5, 4}};
  if (signed_volume(prism) < 0) prism = test::inverted(prism);
  auto cube = cgal::to_surface_mesh<cgal::ExactMesh>(test::cube(Vec3(-1, -1, -1), 2));
  auto groove = cgal::to_surface_mesh<cgal::ExactMesh>(prism);
  cgal::ExactMesh grooved;
  EXPECT_TRUE(
      CGAL::Polygon_mesh_processing::corefine_and_compute_difference(cube, groove, grooved));
  CGAL::Polygon_mesh_processing::triangulate_faces(grooved);
  return cgal::from_surface_mesh(grooved);
}

// The box on the groove's side, bounded by the plane of its bottom edge, is cut into a block
// pinched along that edge; cut again with its face there moved off by contact_clearance, both
// blocks are proper solids that hold the whole solid but that layer.
TEST(BuildBlocks, APinchedBlockIsCutAgainWithItsFaceMovedOffThePinch) {
  const Mesh solid = cube_with_groove_to_plane();
  ASSERT_TRUE(check_solid(solid).usable());
  // The second box is partitioned (its clip is pinched), into itself.
  const std::vector<ResolvedBox> order = {{box(-1.1, -1.1, -1.1, 0, 1.1, 1.1), Direction::neg_x, 0},
                                          {box(0, -1.1, -1.1, 1.1, 1.1, 1.1), Direction::pos_x, 1}};
  const RegionClipper clipper(solid);
  BlocksResult result = build_blocks(solid, clipper, order);
  ASSERT_EQ(result.blocks.size(), 2U);
  EXPECT_EQ(result.stats.partitioned_regions, 1);
  EXPECT_FALSE(is_closed_manifold(result.blocks[1].mesh));

  EXPECT_EQ(free_pinched_blocks(solid, clipper, result), 1);
  EXPECT_EQ(result.stats.unpinched_cells, 1);
  ASSERT_EQ(result.blocks.size(), 2U);
  for (const Block& b : result.blocks) expect_proper_solid(b.mesh, "block");
  EXPECT_EQ(result.blocks[1].order, 1);
  EXPECT_EQ(result.blocks[1].direction, Direction::pos_x);
  const double layer = contact_clearance * bounding_box(solid).diagonal() * 4.0;  // 2 x 2 face
  EXPECT_NEAR(result.blocks[0].volume + result.blocks[1].volume, signed_volume(solid),
              1.01 * layer);
  EXPECT_GT(result.blocks[1].mesh.vertices.size(), 8U);       // the groove is in it
  EXPECT_EQ(free_pinched_blocks(solid, clipper, result), 0);  // nothing left to free
}

TEST(BuildBlocks, OneClipperServesSeveralOrdersOfTheSameSolid) {
  const Mesh solid = shapes::torus();
  const RegionClipper clipper(solid);
  for (const std::vector<ResolvedBox>& order :
       {resolved({box(-2, 0.5, -1, 2, 2, 1), box(-2, -0.1, -1, 2, 2, 1)}, Direction::pos_z),
        resolved({box(-2, -2, 0, 2, 2, 1), box(-2, -2, -1, 2, 2, 0.2)}, Direction::neg_z)}) {
    const BlocksResult own = build_blocks(solid, order);
    const BlocksResult shared = build_blocks(solid, clipper, order);
    ASSERT_EQ(shared.blocks.size(), own.blocks.size());
    ASSERT_FALSE(own.blocks.empty());
    for (std::size_t i = 0; i < own.blocks.size(); ++i) {
      EXPECT_EQ(shared.blocks[i].mesh.vertices, own.blocks[i].mesh.vertices) << i;
      EXPECT_EQ(shared.blocks[i].mesh.faces, own.blocks[i].mesh.faces) << i;
    }
  }
}

TEST(BuildBlocks, ABlockKnowsItsCells) {
  const Mesh torus = shapes::torus();
  const BlocksResult pieces = build_blocks(
      torus, resolved({box(-2, 0.5, -1, 2, 2, 1), box(-2, -0.1, -1, 2, 2, 1)}, Direction::pos_z));
  ASSERT_EQ(pieces.blocks.size(), 3u);
  EXPECT_EQ(pieces.blocks[0].cells, std::vector<Box>{box(-2, 0.5, -1, 2, 2, 1)});
  // The slab's two pieces share its one cell, which is sliced between them across x.
  const RegionClipper clipper(torus);
  const auto expect_exact_cells = [&](const Block& piece, const std::string& what) {
    ASSERT_FALSE(piece.cells.empty()) << what;
    const std::optional<Region> cells = Region::union_of(piece.cells, 1000);
    ASSERT_TRUE(cells.has_value()) << what;
    EXPECT_NEAR(signed_volume(clipper.clip(*cells).mesh), piece.volume, 1e-12) << what;
    EXPECT_GT(piece.volume, 0.0) << what;
  };
  for (int k = 1; k < 3; ++k) {
    expect_exact_cells(pieces.blocks[k], "slab piece " + std::to_string(k));
    ASSERT_EQ(pieces.blocks[k].cells.size(), 1u);
    const Box& slab = pieces.blocks[k].cells[0];
    EXPECT_EQ(slab.lo.y(), -0.1);
    EXPECT_EQ(slab.hi.y(), 0.5);
    EXPECT_TRUE(slab.lo.x() == -2 || slab.hi.x() == 2) << "a slab reaches the cell's wall";
  }
  EXPECT_EQ(pieces.blocks[1].cells[0].hi.x() == pieces.blocks[2].cells[0].lo.x() ||
                pieces.blocks[2].cells[0].hi.x() == pieces.blocks[1].cells[0].lo.x(),
            true);

  // With a slab through the axis taken first, the ring's halves lie in cells of their own:
  // each knows them, and the solid inside them is that half.
  const BlocksResult halves = build_blocks(
      torus, resolved({box(-0.2, -2, -1, 0.2, 2, 1), box(-2, -2, -1, 2, 2, 1)}, Direction::pos_z));
  ASSERT_EQ(halves.blocks.size(), 4u);  // two bits of the ring in the slab, two halves
  for (int k = 2; k < 4; ++k) expect_exact_cells(halves.blocks[k], "half " + std::to_string(k));

  const Mesh solid = shapes::box();  // [0, 2]^3: a corner bite, then the rest
  const BlocksResult corner = build_blocks(
      solid, resolved({box(1, 1, 1, 3, 3, 3), box(-1, -1, -1, 3, 3, 3)}, Direction::pos_z));
  ASSERT_EQ(corner.blocks.size(), 2u);
  const Region rest(box(-1, -1, -1, 3, 3, 3), {box(1, 1, 1, 3, 3, 3)});
  EXPECT_EQ(corner.blocks[1].cells, rest.box_partition());
}

TEST(BuildBlocks, PiecesWithoutInputSurfaceAreDroppedAndMeasured) {
  // The box shape's core, then a shell around it: the core region holds no input surface.
  const Mesh solid = shapes::box();
  const BlocksResult result =
      build_blocks(solid, resolved({box(-1, -1, 1.5, 3, 3, 3), box(0.5, 0.5, 0.5, 1.5, 1.5, 1.5),
                                    box(-1, -1, -1, 3, 3, 1.5)},
                                   Direction::pos_z));
  ASSERT_EQ(result.blocks.size(), 2u);
  EXPECT_EQ(result.stats.inner_pieces, 1);
  EXPECT_NEAR(result.stats.inner_volume, 1.0, 1e-12);
  double total = result.stats.inner_volume;
  for (const Block& b : result.blocks) {
    expect_proper_solid(b.mesh, "block");
    total += b.volume;
  }
  EXPECT_NEAR(total, 8.0, 1e-12);
}

TEST(BuildBlocks, SameBlocksWhateverTheThreadCount) {
  const Mesh solid = shapes::blob();
  const Box b = bounding_box(solid);
  std::vector<Box> boxes;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      Box cell = b;
      cell.lo.x() = b.lo.x() + (b.hi.x() - b.lo.x()) * (i / 4.0 - 0.05);
      cell.hi.x() = b.lo.x() + (b.hi.x() - b.lo.x()) * ((i + 1) / 4.0 + 0.05);
      cell.lo.z() = b.lo.z() + (b.hi.z() - b.lo.z()) * (j / 3.0 - 0.05);
      cell.hi.z() = b.lo.z() + (b.hi.z() - b.lo.z()) * ((j + 1) / 3.0 + 0.05);
      boxes.push_back(cell);
    }
  }
  const std::vector<ResolvedBox> order = resolved(boxes, Direction::neg_y);
  BlocksResult one;
  {
    const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = build_blocks(solid, order);
  }
  const BlocksResult many = build_blocks(solid, order);
  ASSERT_EQ(one.blocks.size(), many.blocks.size());
  double total = one.stats.inner_volume;
  for (std::size_t i = 0; i < one.blocks.size(); ++i) {
    EXPECT_EQ(one.blocks[i].mesh.vertices, many.blocks[i].mesh.vertices);
    EXPECT_EQ(one.blocks[i].mesh.faces, many.blocks[i].mesh.faces);
    expect_proper_solid(one.blocks[i].mesh, "block " + std::to_string(i));
    total += one.blocks[i].volume;
  }
  EXPECT_NEAR(total, signed_volume(solid), 1e-9);
}

// ---------------------------------------------------------------------------------------
// End to end: the shapes whose faces are coplanar with box faces decompose validly.

class DecomposeShape : public testing::TestWithParam<std::string> {};

TEST_P(DecomposeShape, IsValid) {
  const std::filesystem::path dir = test::scratch_dir("blocks_" + GetParam());
  const std::string mesh = (dir / "shape.obj").string();
  ASSERT_EQ(test::run_cli({"generate", GetParam(), "-o", mesh}).exit_code, 0);
  const test::CliResult run = test::run_cli(
      {"decompose", mesh, "-o", (dir / "out").string(), "--orientation", "none", "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
}

INSTANTIATE_TEST_SUITE_P(Shapes, DecomposeShape,
                         testing::Values("mushroom", "spiky-cube", "stairs", "holed-slab"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// ---------------------------------------------------------------------------------------
// merge_blocks

// The blocks of `solid` inside boxes given with their directions, in processing order.
std::vector<Block> cut(const Mesh& solid, const std::vector<std::pair<Box, Direction>>& boxes) {
  std::vector<ResolvedBox> order;
  for (const auto& [b, d] : boxes) order.push_back({b, d, static_cast<int>(order.size())});
  return build_blocks(solid, order).blocks;
}

MergeRules no_chamber(const Mesh& solid) {
  return {SizeLimits{bounding_box(solid), {}}};
}

// The shared validator's verdict on blocks of `solid`, with their declared directions.
bool valid_decomposition(const Mesh& solid, const std::vector<Block>& blocks) {
  std::vector<BlockInput> inputs;
  for (const Block& b : blocks) inputs.push_back({b.mesh, b.direction, "block", b.base});
  const ValidationReport report = validate_decomposition(solid, inputs);
  EXPECT_TRUE(report.valid) << to_text(report);
  return report.valid;
}

constexpr Direction up = Direction::pos_z;

TEST(MergeBlocks, StackedHalvesOfABoxBecomeOneBlock) {
  const Mesh solid = shapes::box();  // [0, 2]^3
  std::vector<Block> blocks =
      cut(solid, {{box(-1, -1, 1, 3, 3, 3), up}, {box(-1, -1, -1, 3, 3, 3), up}});
  ASSERT_EQ(blocks.size(), 2u);
  const MergeStats stats = merge_blocks(blocks, no_chamber(solid));
  EXPECT_EQ(stats.merged, 1);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].direction, up);
  EXPECT_EQ(blocks[0].base, 0.0);
  EXPECT_EQ(blocks[0].order, 0);
  EXPECT_EQ(blocks[0].merged_orders, std::vector<int>{1});
  EXPECT_EQ(blocks[0].box, box(-1, -1, -1, 3, 3, 3));
  EXPECT_NEAR(blocks[0].volume, 8.0, 1e-12);
  expect_proper_solid(blocks[0].mesh, "merged block");
  valid_decomposition(solid, blocks);
}

TEST(MergeBlocks, GluedBlocksAreUnitedByClippingTheSolid) {
  // Two stacked halves of the box shape: the clip of the solid in both blocks' cells is the
  // same solid as the boolean of their meshes.
  const Mesh solid = shapes::box();
  const std::vector<Block> stacked =
      cut(solid, {{box(-1, -1, 1, 3, 3, 3), up}, {box(-1, -1, -1, 3, 3, 3), up}});
  ASSERT_EQ(stacked.size(), 2u);
  ASSERT_FALSE(stacked[0].cells.empty());
  std::vector<Block> clipped = stacked;
  const MergeStats stats = merge_blocks(clipped, no_chamber(solid), &solid);
  EXPECT_EQ(stats.merged, 1);
  EXPECT_EQ(stats.clipped, 1);
  std::vector<Block> corefined = stacked;
  EXPECT_EQ(merge_blocks(corefined, no_chamber(solid)).clipped, 0);
  ASSERT_EQ(clipped.size(), 1u);
  ASSERT_EQ(corefined.size(), 1u);
  EXPECT_NEAR(clipped[0].volume, corefined[0].volume, 1e-12);
  EXPECT_EQ(bounding_box(clipped[0].mesh), bounding_box(corefined[0].mesh));
  EXPECT_EQ(clipped[0].direction, corefined[0].direction);
  EXPECT_EQ(clipped[0].cells.size(), 2u);  // the merged block knows its cells too
  expect_proper_solid(clipped[0].mesh, "clipped union");
  valid_decomposition(solid, clipped);
}

TEST(MergeBlocks, ASliverMilledTheOtherWayJoinsItsNeighbour) {
  // A slab 0.01 thick on top, milled downwards (its base is the box's top face), and the rest
  // milled upwards: together they are one upward block.
  const Mesh solid = shapes::box();
  std::vector<Block> blocks =
      cut(solid, {{box(-1, -1, 1.99, 3, 3, 3), Direction::neg_z}, {box(-1, -1, -1, 3, 3, 3), up}});
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(merge_blocks(blocks, no_chamber(solid)).merged, 1);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].direction, up);  // the larger block's direction
  EXPECT_EQ(blocks[0].base, 0.0);
  valid_decomposition(solid, blocks);
}

TEST(MergeBlocks, MergesChainOverRounds) {
  const Mesh solid = shapes::box();
  std::vector<Block> blocks = cut(solid, {{box(-1, -1, 1.5, 3, 3, 3), up},
                                          {box(-1, -1, 1, 3, 3, 3), up},
                                          {box(-1, -1, 0.5, 3, 3, 3), Direction::neg_z},
                                          {box(-1, -1, -1, 3, 3, 3), up}});
  ASSERT_EQ(blocks.size(), 4u);
  EXPECT_EQ(merge_blocks(blocks, no_chamber(solid)).merged, 3);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].merged_orders, (std::vector<int>{1, 2, 3}));
  valid_decomposition(solid, blocks);
}

TEST(MergeBlocks, AnOverhangingCapStaysApartFromItsStem) {
  // The cap's underside faces down around the stem: no direction makes the union a height
  // field (the dome rules out milling it downwards).
  const Mesh solid = shapes::mushroom();  // stem z in [0, 1], cap above
  std::vector<Block> blocks =
      cut(solid, {{box(-1, -1, 1, 1, 1, 2), up}, {box(-1, -1, -1, 1, 1, 1), up}});
  ASSERT_EQ(blocks.size(), 2u);
  const MergeStats stats = merge_blocks(blocks, no_chamber(solid));
  EXPECT_EQ(stats.merged, 0);
  EXPECT_EQ(stats.unions, 0);  // the quick tests rule it out
  EXPECT_EQ(blocks.size(), 2u);
  valid_decomposition(solid, blocks);
}

TEST(MergeBlocks, TheUnionMustFitTheChamber) {
  const Mesh solid = shapes::box();
  const std::vector<Block> halves =
      cut(solid, {{box(-1, -1, 1, 3, 3, 3), up}, {box(-1, -1, -1, 3, 3, 3), up}});
  std::vector<Block> blocks = halves;
  EXPECT_EQ(merge_blocks(blocks, {SizeLimits{bounding_box(solid), Vec3(3, 3, 1.5)}}).merged, 0);
  EXPECT_EQ(blocks.size(), 2u);
  blocks = halves;
  EXPECT_EQ(merge_blocks(blocks, {SizeLimits{bounding_box(solid), Vec3(3, 3, 2)}}).merged, 1);
}

TEST(MergeBlocks, ABlockThatIsNoManifoldIsUnitedOnlyByClipping) {
  // An L of three unit cubes standing on z = 0: the block of two cubes sharing an edge (as a
  // box's clip comes out where the solid touches itself) and the cube filling the corner.
  // Their union is a valid block, but CGAL's corefinement requires manifold inputs (on a
  // pinched vertex it can loop forever), so only the clip of the solid may unite them.
  Mesh pinched = test::combined(test::cube(Vec3(0, 0, 0)), test::cube(Vec3(1, 1, 0)));
  merge_duplicate_vertices(pinched);
  ASSERT_FALSE(is_closed_manifold(pinched));
  Block two;
  two.mesh = pinched;
  two.direction = up;
  two.box = box(0, 0, 0, 2, 2, 1);
  two.order = 0;
  two.volume = 2.0;
  two.cells = {box(0, 0, 0, 1, 1, 1), box(1, 1, 0, 2, 2, 1)};
  Block corner;
  corner.mesh = test::cube(Vec3(1, 0, 0));
  corner.direction = up;
  corner.box = box(1, 0, 0, 2, 1, 1);
  corner.order = 1;
  corner.volume = 1.0;
  corner.cells = {corner.box};
  // The L as one closed mesh: the lower half of the box [0, 2]^3 without its x < 1, y > 1 part.
  const Mesh solid = RegionClipper(shapes::box())
                         .clip(Region(box(-1, -1, -1, 3, 3, 1), {box(-1, 1, -1, 1, 3, 2)}))
                         .mesh;
  ASSERT_TRUE(check_solid(solid).usable());
  ASSERT_NEAR(signed_volume(solid), 3.0, 1e-12);

  std::vector<Block> blocks{two, corner};
  EXPECT_EQ(merge_blocks(blocks, no_chamber(solid)).merged, 0);
  EXPECT_EQ(blocks.size(), 2u);

  blocks = {two, corner};
  const MergeStats clipped = merge_blocks(blocks, no_chamber(solid), &solid);
  EXPECT_EQ(clipped.merged, 1);
  EXPECT_EQ(clipped.clipped, 1);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_NEAR(blocks[0].volume, 3.0, 1e-12);
  expect_proper_solid(blocks[0].mesh, "the L");
}

TEST(MergeBlocks, ASliverNoNeighbourTakesWholeIsSplitBetweenTwo) {
  // A slab on top of two columns; the chamber (1.2 x 1.2 tray, 2.5 high) admits a column
  // with half the slab but neither the slab with a whole column nor the two columns together.
  const Mesh solid = shapes::box({2.0, 1.0, 2.0, 8});
  const std::vector<Block> cut_apart = cut(solid, {{box(-1, -1, 1.99, 3, 2, 3), Direction::neg_z},
                                                   {box(-1, -1, -1, 1, 2, 3), up},
                                                   {box(1, -1, -1, 3, 2, 3), up}});
  ASSERT_EQ(cut_apart.size(), 3u);
  const SizeLimits tray{bounding_box(solid), Vec3(1.2, 1.2, 2.5)};
  std::vector<Block> blocks = cut_apart;
  EXPECT_EQ(merge_blocks(blocks, {tray}).removed(), 0);  // splitting is off by default
  EXPECT_EQ(blocks.size(), 3u);

  blocks = cut_apart;  // a budget too small for the slab's planes
  EXPECT_EQ(merge_blocks(blocks, {tray, 0.0, 0.1, 1}).split, 0);
  EXPECT_EQ(blocks.size(), 3u);

  blocks = cut_apart;  // with the solid, the parts (cells cut by the plane) join by clipping
  const MergeStats clipped = merge_blocks(blocks, {tray, 0.0, 0.1}, &solid);
  EXPECT_EQ(clipped.split, 1);
  EXPECT_EQ(clipped.clipped, 2);
  EXPECT_EQ(blocks.size(), 2u);
  valid_decomposition(solid, blocks);

  blocks = cut_apart;
  const MergeStats stats = merge_blocks(blocks, {tray, 0.0, 0.1});
  EXPECT_EQ(stats.split, 1);
  EXPECT_EQ(stats.clipped, 0);
  EXPECT_EQ(stats.merged, 0);
  ASSERT_EQ(blocks.size(), 2u);
  for (const Block& b : blocks) {
    EXPECT_EQ(b.direction, up);
    EXPECT_EQ(b.merged_orders, std::vector<int>{static_cast<int>(1 + (&b - blocks.data()))});
    EXPECT_EQ(b.order, 0);  // the slab's position: it came first
    EXPECT_NEAR(b.volume, 2.0, 1e-12);
    EXPECT_TRUE(tray.admits(bounding_box(b.mesh), b.direction));
  }
  valid_decomposition(solid, blocks);
}

TEST(MergeBlocks, SameBlocksWhateverTheThreadCount) {
  // A box cut into 3 x 3 columns milled upwards, with a bite taken out of one corner first:
  // columns merge pairwise over several rounds.
  const Mesh solid = shapes::box();
  std::vector<std::pair<Box, Direction>> boxes{{box(1.5, 1.5, 1.5, 3, 3, 3), Direction::neg_x}};
  const auto edge = [](int i) { return i == 0 ? -1.0 : i == 3 ? 3.0 : i * 2.0 / 3.0; };
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      boxes.push_back({box(edge(i), edge(j), -1, edge(i + 1), edge(j + 1), 3), up});
  }
  const std::vector<Block> blocks = cut(solid, boxes);
  ASSERT_EQ(blocks.size(), 10u);
  for (const Mesh* cells_from : {static_cast<const Mesh*>(nullptr), &solid}) {
    std::vector<Block> one = blocks;
    {
      const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      merge_blocks(one, no_chamber(solid), cells_from);
    }
    std::vector<Block> many = blocks;
    const MergeStats stats = merge_blocks(many, no_chamber(solid), cells_from);
    EXPECT_GE(stats.merged, 8);
    ASSERT_EQ(one.size(), many.size());
    for (std::size_t i = 0; i < one.size(); ++i) {
      EXPECT_EQ(one[i].mesh.vertices, many[i].mesh.vertices);
      EXPECT_EQ(one[i].mesh.faces, many[i].mesh.faces);
      EXPECT_EQ(one[i].direction, many[i].direction);
    }
    valid_decomposition(solid, many);
  }
}

}  // namespace
}  // namespace hfb
