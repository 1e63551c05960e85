#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "hfb/core/box_set_key.hpp"
#include "hfb/core/error.hpp"
#include "hfb/core/geometry.hpp"
#include "hfb/core/raster.hpp"
#include "hfb/core/staged_output.hpp"
#include "hfb/core/units.hpp"

#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

TEST(Direction, NamesRoundTrip) {
  for (Direction d : all_directions) {
    EXPECT_EQ(parse_direction(to_string(d)), d);
    EXPECT_EQ(opposite(opposite(d)), d);
    EXPECT_NE(opposite(d), d);
    EXPECT_DOUBLE_EQ(unit_vector(d).norm(), 1.0);
    EXPECT_DOUBLE_EQ(unit_vector(d)[axis_of(d)], sign_of(d));
  }
  EXPECT_FALSE(parse_direction("z"));
  EXPECT_FALSE(parse_direction("+w"));
}

TEST(Box, InteriorOverlapIgnoresTouchingFaces) {
  const Box a{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  const Box touching{Vec3(1, 0, 0), Vec3(2, 1, 1)};
  const Box overlapping{Vec3(0.5, 0.5, 0.5), Vec3(2, 2, 2)};
  EXPECT_FALSE(a.overlaps_interior(touching));
  EXPECT_TRUE(a.intersects(touching));
  EXPECT_TRUE(a.overlaps_interior(overlapping));
  EXPECT_DOUBLE_EQ(a.intersection(overlapping).volume(), 0.125);
  EXPECT_TRUE(Box{}.empty());
  EXPECT_EQ(Box{}.volume(), 0.0);
}

TEST(BoxSetKey, TheSetsOrderAndRepeatsDoNotMatterItsBoxesDo) {
  const Box a{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  const Box b{Vec3(0.5, 0, 0), Vec3(2, 1, 1)};
  const Box c{Vec3(0, 0.5, 0), Vec3(1, 2, 1)};
  const BoxSetKeyHash hash;
  const BoxSetKey key = box_set_key({1}, a, {b, c});
  EXPECT_EQ(box_set_key({1}, a, {c, b, c}), key);
  EXPECT_EQ(hash(box_set_key({1}, a, {c, b})), hash(key));
  EXPECT_NE(box_set_key({2}, a, {b, c}), key);  // another tag
  EXPECT_NE(box_set_key({1}, b, {a, c}), key);  // the box is not one of the set
  EXPECT_NE(box_set_key({1}, a, {b}), key);
  const Box near_c{Vec3(0, 0.5, 0), Vec3(1, std::nextafter(2.0, 3.0), 1)};
  EXPECT_NE(box_set_key({1}, a, {b, near_c}), key);
  // -0 and 0 are the same coordinate, so the same key with the same hash.
  const Box negative_zero{Vec3(-0.0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_EQ(box_set_key({}, negative_zero, {}), box_set_key({}, a, {}));
  EXPECT_EQ(hash(box_set_key({}, negative_zero, {})), hash(box_set_key({}, a, {})));
}

// The rasterisers test only the pixels of a row the triangle crosses.
TEST(RowInterval, IsWhereTheRowCrossesTheTriangle) {
  const Vec3 a(0, 0, 7), b(4, 0, 7), c(0, 2, 7);
  const auto [first, last] = row_interval(a, b, c, 1.0);
  EXPECT_DOUBLE_EQ(first, 0.0);
  EXPECT_DOUBLE_EQ(last, 2.0);
  // The corners' order does not matter; a row on the horizontal edge takes it whole.
  const auto [edge_first, edge_last] = row_interval(c, b, a, 0.0);
  EXPECT_DOUBLE_EQ(edge_first, 0.0);
  EXPECT_DOUBLE_EQ(edge_last, 4.0);
  // A row beyond the triangle is clamped to its nearest point: never empty.
  const auto [above_first, above_last] = row_interval(a, b, c, 5.0);
  EXPECT_DOUBLE_EQ(above_first, 0.0);
  EXPECT_DOUBLE_EQ(above_last, 0.0);
  const auto [below_first, below_last] = row_interval(a, b, c, -1.0);
  EXPECT_DOUBLE_EQ(below_first, 0.0);
  EXPECT_DOUBLE_EQ(below_last, 4.0);
}

TEST(Units, Conversions) {
  EXPECT_EQ(parse_unit("in"), Unit::in);
  EXPECT_DOUBLE_EQ(millimetres_per_unit(Unit::in), 25.4);
  EXPECT_DOUBLE_EQ(millimetres_per_unit(Unit::m), 1000.0);
  EXPECT_FALSE(parse_unit("furlong"));
}

TEST(StagedDirectory, AppearsOnlyOnCommit) {
  const fs::path root = test::scratch_dir("staged-dir");
  const fs::path target = root / "out";
  {
    StagedDirectory staged(target);
    test::write_file(staged.path() / "a.txt", "a");
    EXPECT_FALSE(fs::exists(target));
  }
  EXPECT_FALSE(fs::exists(target));  // destroyed without commit: nothing left behind
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 0);

  test::write_file(root / "stale.txt", "x");
  fs::create_directories(target);
  test::write_file(target / "old.txt", "old");
  StagedDirectory staged(target);
  test::write_file(staged.path() / "new.txt", "new");
  staged.commit();
  EXPECT_TRUE(fs::exists(target / "new.txt"));
  EXPECT_FALSE(fs::exists(target / "old.txt"));
}

TEST(StagedOutput, RefusesToOverwriteAnInput) {
  const fs::path root = test::scratch_dir("staged-input");
  test::write_file(root / "model.obj", "v 0 0 0\n");
  EXPECT_THROW(StagedFile(root / "model.obj", {root / "model.obj"}), UsageError);
  EXPECT_THROW(StagedDirectory(root, {root / "model.obj"}), UsageError);
  EXPECT_NO_THROW(StagedFile(root / "other.obj", {root / "model.obj"}));
}

}  // namespace
}  // namespace hfb
