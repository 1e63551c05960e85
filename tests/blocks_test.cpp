// The blocks stage: regions, the exact region clipper (against CGAL's corefinement where that
// works, and on the coplanar configurations where corefinement plus rounding does not), and
// build_blocks.
#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "hfb/blocks/blocks.hpp"
#include "hfb/blocks/region.hpp"
#include "hfb/blocks/region_clip.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/shapes/shapes.hpp"
#include "hfb/validate/validate.hpp"
#include "support/box_union.hpp"
#include "support/support.hpp"

namespace hfb {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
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
         std::to_string(d.failed_caps) + ", merged vertices " +
         std::to_string(d.merged_vertices) + ", degenerate faces " +
         std::to_string(d.degenerate_faces);
}

TEST(RegionClip, SpikyCubeHalf) {
  const Mesh solid = shapes::spiky_cube();
  const RegionClipper clipper(solid);
  const ClippedSolid cut = clipper.clip(Region(box(-2, -2, -2, 0, 2, 2), {}));
  EXPECT_TRUE(cut.defects.ok()) << describe(cut.defects);
  EXPECT_NEAR(exact_volume(cut), 5.44, 1e-9);
  int shown = 0;
  for (std::size_t f = 0; f < cut.mesh.faces.size() && shown < 6; ++f) {
    const auto& t = cut.mesh.faces[f];
    const auto& e = cut.exact_vertices;
    if (!CGAL::collinear(e[t[0]], e[t[1]], e[t[2]]) ) {
      const auto& m = cut.mesh.vertices;
      cgal::Epick::Point_3 a(m[t[0]].x(), m[t[0]].y(), m[t[0]].z()), b(m[t[1]].x(), m[t[1]].y(), m[t[1]].z()), c(m[t[2]].x(), m[t[2]].y(), m[t[2]].z());
      if (!CGAL::collinear(a, b, c)) continue;
    }
    ++shown;
    std::printf("face %zu on_solid %d exact-collinear %d\n", f, cut.on_solid[f], (int)CGAL::collinear(e[t[0]], e[t[1]], e[t[2]]));
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = cut.mesh.vertices[t[k]];
      const bool is_solid = std::find(solid.vertices.begin(), solid.vertices.end(), p) != solid.vertices.end() && e[t[k]] == cgal::Epeck::Point_3(p.x(), p.y(), p.z());
      std::printf("  %.17g %.17g %.17g solid %d  exact y %s\n", p.x(), p.y(), p.z(), (int)is_solid, CGAL::exact(e[t[k]].y()).get_str().c_str());
    }
  }
}

}  // namespace
}  // namespace hfb
