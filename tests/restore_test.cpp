// Paper 4.5 end to end: a detailed (noisy) shape, its smoothed copy decomposed into fewer
// blocks, the details restored within the blocks, and the blocks still valid.
#include "hfb/restore/restore.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "hfb/core/error.hpp"
#include "hfb/decompose.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/restore/deviation.hpp"
#include "hfb/shapes/shapes.hpp"
#include "hfb/smooth/taubin.hpp"

#include "support/support.hpp"

namespace hfb {
namespace {

bool strictly_inside(const Box& box, const Vec3& p) {
  return (p.array() > box.lo.array()).all() && (p.array() < box.hi.array()).all();
}

const SmoothOptions smoothing{20, 0.5, -0.53};

const Mesh& noisy() {
  static const Mesh mesh = shapes::noisy_sphere({1.0, 4, 0.2, 1});
  return mesh;
}

// The paper's candidate boxes (one pruned pass, one set): these tests measure what smoothing
// and restoration do, not hfblocks' search for fewer blocks, which finds 6 blocks for the
// plain noisy sphere too, and 14 for the egea at a mean deviation of 1.5e-4 (its restoration
// pulls more back), where the paper's boxes give 15 at 6.3e-5.
DecomposeOptions options(int smooth_iterations) {
  DecomposeOptions o;
  o.orientation = OrientationMode::none;
  o.smooth.iterations = smooth_iterations;
  o.candidate_sets = 1;
  o.grow.reseed_below = 0;
  return o;
}

// The decomposition of the smoothed noisy sphere, computed once.
const Decomposition& smoothed_decomposition() {
  static const Decomposition d = decompose(noisy(), options(smoothing.iterations));
  return d;
}

TEST(Restore, SmoothingLowersTheBlockCountAndRestorationBringsTheDetailsBack) {
  const Decomposition plain = decompose(noisy(), options(0));
  ASSERT_TRUE(plain.validation->valid) << to_text(*plain.validation);
  EXPECT_FALSE(plain.faithfulness);

  const Decomposition& d = smoothed_decomposition();
  ASSERT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_TRUE(d.faithfulness);
  const Faithfulness& f = *d.faithfulness;
  EXPECT_TRUE(f.restored);
  EXPECT_LT(d.blocks.blocks.size(), plain.blocks.blocks.size());
  EXPECT_EQ(static_cast<int>(d.blocks.blocks.size()), f.smoothed_blocks);
  // The paper's figure: mean deviation below 1e-4 of the diagonal, from a smoothed copy that
  // deviates ten times more.
  EXPECT_LT(f.deviation.mean_relative, 1e-4);
  EXPECT_GT(f.smoothed_deviation.mean_relative, 10 * f.deviation.mean_relative);
  EXPECT_LE(f.deviation.max_relative, f.smoothed_deviation.max_relative);
  EXPECT_LT(f.restore.not_restored_fraction(), 0.2);
  EXPECT_LT(f.restore.energy_restored, 0.5 * f.restore.energy_smoothed);
  // The blocks were validated against the restored surface, which is a proper solid.
  EXPECT_TRUE(check_solid(d.solid).usable());
  EXPECT_EQ(d.solid.faces, noisy().faces);
}

TEST(Restore, EveryVertexStaysInItsRegionAndNoFaceTurnsAgainstItsBlocks) {
  const Decomposition& d = smoothed_decomposition();
  const Mesh smoothed = taubin_smooth(noisy(), smoothing);
  const RestoreResult r = restore_details(noisy(), smoothed, d.resolve.order, {});
  const auto& order = d.resolve.order;
  for (std::size_t v = 0; v < r.surface.vertices.size(); ++v) {
    const int region = r.vertex_region[v];
    ASSERT_GE(region, 0);
    const Vec3& p = r.surface.vertices[v];
    EXPECT_TRUE(order[region].box.contains(p)) << "vertex " << v;
    for (int j = 0; j < region; ++j) {
      EXPECT_FALSE(strictly_inside(order[j].box, p)) << "vertex " << v << " entered box " << j;
    }
  }
  // A face whose centroid lies inside a region is (partly) in that region's block: it must
  // face the block's direction there.
  int checked = 0;
  for (int f = 0; f < static_cast<int>(r.surface.faces.size()); ++f) {
    const Triangle& t = r.surface.faces[f];
    const Vec3 centroid =
        (r.surface.vertices[t[0]] + r.surface.vertices[t[1]] + r.surface.vertices[t[2]]) / 3.0;
    const auto region = std::find_if(
        order.begin(), order.end(), [&](const ResolvedBox& b) { return b.box.contains(centroid); });
    if (region == order.end() || !strictly_inside(region->box, centroid)) continue;
    const Vec3 n = area_vector(r.surface, f);
    EXPECT_GT(sign_of(region->direction) * n[axis_of(region->direction)], 0.0) << "face " << f;
    ++checked;
  }
  EXPECT_GT(checked, static_cast<int>(r.surface.faces.size()) / 2);
  EXPECT_TRUE(check_solid(r.surface).usable());
  EXPECT_EQ(r.stats.vertices, static_cast<int>(noisy().vertices.size()));
}

TEST(Restore, LimitsAndConnectivity) {
  const Decomposition& d = smoothed_decomposition();
  const Mesh smoothed = taubin_smooth(noisy(), smoothing);
  // Nothing may move: the smoothed surface comes back.
  const std::vector<double> none(noisy().vertices.size(), 0.0);
  const RestoreResult kept = restore_details(noisy(), smoothed, d.resolve.order, {}, none);
  EXPECT_EQ(kept.surface.vertices, smoothed.vertices);
  EXPECT_EQ(kept.stats.not_fully_restored, kept.stats.vertices);
  // A different mesh is refused with its counts.
  const Mesh other = shapes::sphere({1.0, 3});
  try {
    restore_details(noisy(), other, d.resolve.order, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("642 vertices"), std::string::npos) << e.what();
  }
  RestoreOptions bad;
  bad.min_facing = 0.0;
  EXPECT_THROW(restore_details(noisy(), smoothed, d.resolve.order, bad), UsageError);
}

TEST(Deviation, IsZeroForTheSameSurfaceAndTheOffsetOfASphere) {
  const Mesh sphere = shapes::sphere({1.0, 4});
  const DeviationOptions few{20000, 1};
  EXPECT_LT(surface_deviation(sphere, sphere, few).max_relative, 1e-12);
  Mesh larger = sphere;
  for (Vec3& v : larger.vertices) v *= 1.01;
  const Deviation dev = surface_deviation(larger, sphere, few);
  const double diagonal = bounding_box_diagonal(sphere);
  EXPECT_NEAR(dev.diagonal, diagonal, 1e-12);
  // Vertices are 0.01 away; points inside the faces a little less (flat faces).
  EXPECT_NEAR(dev.max_relative, 0.01 / diagonal, 0.001 / diagonal);
  EXPECT_NEAR(dev.mean_relative, 0.01 / diagonal, 0.002 / diagonal);
}

TEST(Restore, TheSmoothedModelsOfThePaper) {
  const auto models = test::shared_models_dir();
  if (!models) GTEST_SKIP() << "shared models folder not found (set HFB_MODELS_DIR)";
  const Mesh input = load_solid(*models / "egea.obj").mesh;
  const Mesh smoothed = load_solid(*models / "egea-smooth.obj").mesh;
  DecomposeOptions o = options(0);
  o.field.max_height = MaxHeight{0.1};
  const Decomposition d = decompose(input, o, {}, nullptr, &smoothed);
  ASSERT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_TRUE(d.faithfulness && d.faithfulness->restored);
  EXPECT_EQ(d.faithfulness->source, "given");
  EXPECT_LT(d.faithfulness->deviation.mean_relative, 1e-4);
}

}  // namespace
}  // namespace hfb
