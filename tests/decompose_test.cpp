// The pipeline's orientation search (DecomposeOptions::orientations): several orientations
// are decomposed, only a valid result is chosen, and never one with more blocks than the best
// orientation alone gives.
#include "hfb/decompose.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb {
namespace {

// A torus about z: the best orientation of the objective tilts it (more blocks), the input's
// own frame mills it as two halves. The tilt gains under 1% of the objective, so the default
// identity tolerance would keep the input's frame first; these tests take any gain.
Mesh torus() {
  return shapes::torus();
}

DecomposeOptions with_orientations(int k) {
  DecomposeOptions options;
  options.orientations = k;
  options.orient.identity_tolerance = 1e-6;
  return options;
}

TEST(OrientationSearch, SeveralOrientationsChooseAValidResultWithNoMoreBlocks) {
  const Mesh mesh = torus();
  const Decomposition one = decompose(mesh, with_orientations(1));
  const Decomposition several = decompose(mesh, with_orientations(3));

  ASSERT_EQ(one.orientation_trials.size(), 1u);
  EXPECT_TRUE(one.rotation.isApprox(orient(mesh, with_orientations(1).orient).rotation, 0.0));
  // The candidates of the objective, then the input's frame (not among them here).
  ASSERT_GE(several.orientation_trials.size(), 2u);
  EXPECT_TRUE(several.orientation_trials.back().rotation == Eigen::Matrix3d::Identity());
  EXPECT_TRUE(several.orientation_trials.front().rotation.isApprox(one.rotation, 0.0));

  ASSERT_TRUE(several.validation);
  EXPECT_TRUE(several.validation->valid);
  const OrientationTrial& chosen = several.orientation_trials[several.chosen_trial];
  EXPECT_TRUE(chosen.valid);
  EXPECT_EQ(chosen.blocks, static_cast<int>(several.blocks.blocks.size()));
  EXPECT_TRUE(chosen.rotation.isApprox(several.rotation, 0.0));
  for (const OrientationTrial& t : several.orientation_trials) {
    if (t.valid) {
      EXPECT_LE(chosen.blocks, t.blocks);
    }
  }
  if (one.validation->valid) {
    EXPECT_LE(several.blocks.blocks.size(), one.blocks.blocks.size());
  }
}

TEST(OrientationSearch, IsDeterministicAndRecordedInTheJson) {
  const Mesh mesh = torus();
  const DecomposeOptions options = with_orientations(2);
  const Decomposition a = decompose(mesh, options);
  const Decomposition b = decompose(mesh, options);
  EXPECT_EQ(a.chosen_trial, b.chosen_trial);
  EXPECT_TRUE(a.rotation == b.rotation);
  ASSERT_EQ(a.blocks.blocks.size(), b.blocks.blocks.size());
  for (std::size_t i = 0; i < a.blocks.blocks.size(); ++i) {
    EXPECT_EQ(a.blocks.blocks[i].mesh.vertices, b.blocks.blocks[i].mesh.vertices);
  }

  const nlohmann::json json = decomposition_json(a, options, "torus.obj");
  ASSERT_EQ(json["orientation_candidates"].size(), a.orientation_trials.size());
  EXPECT_EQ(json["options"]["orientations"], 2);
  int chosen = 0;
  for (std::size_t i = 0; i < a.orientation_trials.size(); ++i) {
    const nlohmann::json& c = json["orientation_candidates"][i];
    EXPECT_EQ(c["blocks"], a.orientation_trials[i].blocks);
    EXPECT_EQ(c["valid"], a.orientation_trials[i].valid);
    EXPECT_DOUBLE_EQ(c["objective"].get<double>(), a.orientation_trials[i].objective);
    EXPECT_EQ(c["rotation"].size(), 3u);
    chosen += c["chosen"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(chosen, 1);
}

TEST(OrientationSearch, RejectsCountsOutOfRangeAndOtherOrientationModes) {
  const Mesh mesh = torus();
  EXPECT_THROW(decompose(mesh, with_orientations(0)), UsageError);
  EXPECT_THROW(decompose(mesh, with_orientations(14)), UsageError);
  DecomposeOptions none = with_orientations(2);
  none.orientation = OrientationMode::none;
  EXPECT_THROW(decompose(mesh, none), UsageError);
}

}  // namespace
}  // namespace hfb
