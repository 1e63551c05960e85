// The pipeline's searches: several orientations (DecomposeOptions::orientations) and several
// candidate sets (candidate_sets) are decomposed, only a valid result is chosen, and never
// one with more blocks than the first alone gives.
#include "hfb/decompose.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/mesh/unite.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/decimated.hpp"
#include "support/meshes.hpp"
#include "support/support.hpp"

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

// Three stacked spheres, united: in the input's frame the horizontal axes see both sides of
// each crease where two spheres meet, in the frame the objective prefers they do not, and
// growth stops at a fold there. The input's frame, tried as a fallback before any blunting,
// gives a few valid blocks of the input as it is.
TEST(OrientationSearch, AFrameThatSeesBothSidesOfACreaseIsFoundBeforeBlunting) {
  const Mesh parts = test::stacked_spheres();
  const SolidCheck check = check_solid(parts);
  const Mesh stack = unite_intersecting_parts(parts, check).value().mesh;
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition d = decompose(stack, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_GE(d.orientation_trials.size(), 2U);
  const OrientationTrial& first = d.orientation_trials.front();
  EXPECT_FALSE(first.completed);
  EXPECT_FALSE(first.fallback);
  EXPECT_NE(first.error.find("cannot be covered by any valid box"), std::string::npos)
      << first.error;
  EXPECT_FALSE(first.rotation == Eigen::Matrix3d::Identity());
  const OrientationTrial& chosen = d.orientation_trials[d.chosen_trial];
  EXPECT_TRUE(chosen.fallback);
  EXPECT_FALSE(chosen.blunted);
  EXPECT_TRUE(chosen.rotation == Eigen::Matrix3d::Identity());
  EXPECT_FALSE(d.faithfulness && d.faithfulness->blunting.rounds > 0);
  EXPECT_LE(d.blocks.blocks.size(), 8U);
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

// Candidate sets (DecomposeOptions::candidate_sets): several seed orders, the result with the
// fewest blocks kept.
DecomposeOptions with_candidate_sets(int n) {
  DecomposeOptions options;
  options.orientation = OrientationMode::none;
  options.candidate_sets = n;
  return options;
}

TEST(CandidateSets, TheKeptSetHasTheFewestBlocksAndIsValid) {
  const Mesh mesh = shapes::blob();
  DecomposeOptions options = with_candidate_sets(3);
  options.merged_sets = 2;
  const Decomposition d = decompose(mesh, options);
  ASSERT_EQ(d.candidate_set_trials.size(), 3u);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid);
  const CandidateSetTrial& kept = d.candidate_set_trials[d.chosen_candidate_set];
  EXPECT_TRUE(kept.validated);
  EXPECT_TRUE(kept.valid);
  EXPECT_TRUE(kept.merged);
  EXPECT_EQ(kept.blocks, static_cast<int>(d.blocks.blocks.size()));
  EXPECT_EQ(kept.chosen_boxes, static_cast<int>(d.chosen.size()));
  int merged = 0, fewest_cut_unmerged = std::numeric_limits<int>::max(), most_cut_merged = 0;
  for (std::size_t k = 0; k < d.candidate_set_trials.size(); ++k) {
    const CandidateSetTrial& t = d.candidate_set_trials[k];
    EXPECT_EQ(t.seed, 1u + k);
    EXPECT_LE(kept.blocks, t.blocks);
    EXPECT_LE(t.blocks, t.cut_blocks);
    if (t.merged) {
      ++merged;
      most_cut_merged = std::max(most_cut_merged, t.cut_blocks);
    } else {
      EXPECT_EQ(t.blocks, t.cut_blocks);
      fewest_cut_unmerged = std::min(fewest_cut_unmerged, t.cut_blocks);
    }
  }
  // The two sets cut into the fewest blocks were merged.
  EXPECT_EQ(merged, 2);
  EXPECT_LE(most_cut_merged, fewest_cut_unmerged);
  // The first set alone is what one candidate set gives.
  const Decomposition one = decompose(mesh, with_candidate_sets(1));
  ASSERT_EQ(one.candidate_set_trials.size(), 1u);
  EXPECT_TRUE(one.candidate_set_trials[0].merged);
  EXPECT_EQ(one.candidate_set_trials[0].cut_blocks, d.candidate_set_trials[0].cut_blocks);
  if (d.candidate_set_trials[0].merged) {
    EXPECT_EQ(one.candidate_set_trials[0].blocks, d.candidate_set_trials[0].blocks);
  }
  EXPECT_LE(d.blocks.blocks.size(), one.blocks.blocks.size());

  const nlohmann::json json = decomposition_json(d, options, "blob.obj");
  ASSERT_EQ(json["candidate_sets"].size(), 3u);
  EXPECT_EQ(json["options"]["candidate_sets"], 3);
  EXPECT_EQ(json["options"]["merged_sets"], 2);
  EXPECT_EQ(json["candidate_sets"][d.chosen_candidate_set]["chosen"], true);
  EXPECT_EQ(json["candidate_sets"][d.chosen_candidate_set]["valid"], true);
  EXPECT_EQ(json["candidate_sets"][d.chosen_candidate_set]["merged"], true);
  EXPECT_EQ(json["candidate_sets"][0]["cut_blocks"], d.candidate_set_trials[0].cut_blocks);
}

TEST(CandidateSets, OnlyTheSetsPromisingTheFewestBlocksAreCut) {
  const Mesh mesh = shapes::blob();
  DecomposeOptions options = with_candidate_sets(5);
  options.cut_sets = 2;
  options.merged_sets = 1;
  const Decomposition d = decompose(mesh, options);
  ASSERT_EQ(d.candidate_set_trials.size(), 5u);
  ASSERT_TRUE(d.validation && d.validation->valid);
  int cut = 0, merged = 0, most_promised_cut = 0;
  int fewest_promised_uncut = std::numeric_limits<int>::max();
  for (const CandidateSetTrial& t : d.candidate_set_trials) {
    EXPECT_GT(t.promised_blocks, 0);
    cut += t.cut ? 1 : 0;
    merged += t.merged ? 1 : 0;
    EXPECT_TRUE(t.cut || (!t.merged && t.blocks == 0 && t.cut_blocks == 0));
    if (t.cut) {
      EXPECT_GT(t.cut_blocks, 0);
      most_promised_cut = std::max(most_promised_cut, t.promised_blocks);
    } else {
      fewest_promised_uncut = std::min(fewest_promised_uncut, t.promised_blocks);
    }
  }
  EXPECT_EQ(cut, 2);  // the first cut set was valid: none was cut on demand
  EXPECT_EQ(merged, 1);
  EXPECT_LE(most_promised_cut, fewest_promised_uncut);
  const CandidateSetTrial& kept = d.candidate_set_trials[d.chosen_candidate_set];
  EXPECT_TRUE(kept.cut && kept.valid);
  EXPECT_EQ(kept.blocks, static_cast<int>(d.blocks.blocks.size()));
  const nlohmann::json json = decomposition_json(d, options, "blob.obj");
  EXPECT_EQ(json["options"]["cut_sets"], 2);
  EXPECT_EQ(json["candidate_sets"][d.chosen_candidate_set]["cut"], true);
  EXPECT_EQ(json["candidate_sets"][0]["promised_blocks"],
            d.candidate_set_trials[0].promised_blocks);
  // The blob's coverings are small enough to finish: every set's cover is proven, and the
  // same on any machine.
  for (std::size_t k = 0; k < d.candidate_set_trials.size(); ++k) {
    EXPECT_EQ(json["candidate_sets"][k]["cover_status"], "optimal") << k;
    EXPECT_EQ(json["candidate_sets"][k]["cover_time_limited"], false) << k;
  }
  EXPECT_EQ(json["figures"]["cover_time_limited"], false);
}

// Seed orders converge on simple shapes; a set resolved as an earlier one was would cut into
// the same blocks, so it is not cut and the next distinct set takes its place.
TEST(CandidateSets, ASetResolvedAsAnEarlierOneIsNotCutAgain) {
  const Mesh mesh = shapes::spiky_cube();
  DecomposeOptions options = with_candidate_sets(6);
  options.cut_sets = 6;
  const Decomposition d = decompose(mesh, options);
  ASSERT_TRUE(d.validation && d.validation->valid);
  int repeated = 0;
  for (std::size_t k = 0; k < d.candidate_set_trials.size(); ++k) {
    const CandidateSetTrial& t = d.candidate_set_trials[k];
    if (t.same_as < 0) {
      EXPECT_TRUE(t.cut) << k;  // every distinct set fits in cut_sets
      continue;
    }
    ++repeated;
    ASSERT_LT(t.same_as, static_cast<int>(k));
    const CandidateSetTrial& first = d.candidate_set_trials[t.same_as];
    EXPECT_LT(first.same_as, 0);
    EXPECT_TRUE(first.cut);
    EXPECT_FALSE(t.cut);
    EXPECT_EQ(t.promised_blocks, first.promised_blocks);
    EXPECT_EQ(t.chosen_boxes, first.chosen_boxes);
  }
  EXPECT_GT(repeated, 0);
  const nlohmann::json json = decomposition_json(d, options, "spiky-cube.obj");
  EXPECT_FALSE(json["candidate_sets"][0].contains("same_as"));
  for (std::size_t k = 0; k < d.candidate_set_trials.size(); ++k) {
    if (d.candidate_set_trials[k].same_as >= 0) {
      EXPECT_EQ(json["candidate_sets"][k]["same_as"], d.candidate_set_trials[k].same_as);
    }
  }
}

// When the first converged_sets sets resolve alike, the seed order does not matter to the
// solid: the other sets are not grown, and the blocks are those all of them would give.
TEST(CandidateSets, SetsThatResolveAlikeStopTheGrowth) {
  const Mesh mesh = shapes::mushroom();
  const Decomposition converged = decompose(mesh, with_candidate_sets(16));
  ASSERT_TRUE(converged.validation && converged.validation->valid);
  ASSERT_EQ(converged.candidate_set_trials.size(), 8u);
  for (std::size_t k = 1; k < 8; ++k) EXPECT_EQ(converged.candidate_set_trials[k].same_as, 0);

  DecomposeOptions every = with_candidate_sets(16);
  every.converged_sets = 0;
  const Decomposition all = decompose(mesh, every);
  ASSERT_EQ(all.candidate_set_trials.size(), 16u);
  for (std::size_t k = 1; k < 16; ++k) EXPECT_EQ(all.candidate_set_trials[k].same_as, 0) << k;
  ASSERT_EQ(all.blocks.blocks.size(), converged.blocks.blocks.size());
  for (std::size_t b = 0; b < all.blocks.blocks.size(); ++b)
    EXPECT_EQ(all.blocks.blocks[b].volume, converged.blocks.blocks[b].volume);
  EXPECT_EQ(decomposition_json(converged, {}, "mushroom.obj")["options"]["converged_sets"], 8);
}

TEST(CandidateSets, SetsThatResolveApartAreAllGrown) {
  const Mesh mesh = shapes::blob();
  const Decomposition d = decompose(mesh, with_candidate_sets(10));
  ASSERT_EQ(d.candidate_set_trials.size(), 10u);
  EXPECT_TRUE(std::any_of(d.candidate_set_trials.begin() + 1, d.candidate_set_trials.begin() + 8,
                          [](const CandidateSetTrial& t) { return t.same_as < 0; }));
}

// A turned blob (bench case "turned 96"): a merged block that rotating into the milling frame
// folds (its file holds no fold) left its overlaps with five neighbours unmeasured, so its set,
// the one with the fewest blocks (40), failed validation and a set of 52 was kept. Those pairs
// are measured on the blocks as written now: the set with the fewest blocks is valid and kept.
TEST(CandidateSets, ABlockThatRotatingFoldsIsMeasuredAsWritten) {
  const Mesh turned = apply_rotation(shapes::blob({0.16, 21, 76180}), parse_rotation("138,193,32"));
  const Decomposition d = decompose(turned, DecomposeOptions{});
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.validation->overlap.pairs_not_computed, 0);
  const CandidateSetTrial& kept = d.candidate_set_trials[d.chosen_candidate_set];
  EXPECT_TRUE(kept.validated && kept.valid);
  for (const CandidateSetTrial& t : d.candidate_set_trials) {
    EXPECT_FALSE(t.validated && !t.valid) << "seed " << t.seed;
    if (t.cut) {
      EXPECT_GE(t.blocks, kept.blocks) << "seed " << t.seed;
    }
  }
}

// A model not aligned with the axes: the blocks are cut in the milling frame and rotated back
// for the files, which rounds again. Two vertices a few ulps apart once met there, leaving
// faces of zero area in a written block (INVALID); they are merged now.
TEST(CandidateSets, BlocksRotatedBackToAnUnalignedInputStayValid) {
  const auto models = test::shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models is absent";
  const Mesh airplane = load_solid(*models / "airplane.obj").mesh;
  const Mesh turned = apply_rotation(airplane, parse_rotation("0,0,45"));
  DecomposeOptions options;
  options.candidate_sets = 1;
  options.grow.random_seed = 3;
  const Decomposition d = decompose(turned, options);
  EXPECT_FALSE(d.rotation == Eigen::Matrix3d::Identity());  // the orientation turned it back
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
}

// The validator rotates the written blocks into the milling frame again; there a block of a
// turned torus wrapped around another with its faces a few ulps inside the other's box, no
// plane proved them apart, and CGAL's corefinement crashed measuring the pair (SIGSEGV). The
// filter now bounds such pairs by slabs of rounding-noise thickness.
TEST(CandidateSets, WrappedBlocksOfATurnedTorusAreValidated) {
  const Mesh turned = apply_rotation(shapes::torus(), parse_rotation("33,12,0"));
  DecomposeOptions options;
  options.field.max_height = MaxHeight{0.05};
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.validation->overlap.pairs_not_computed, 0);
}

// Such a faceted torus decomposed in its own frame: flat facets a few ulps off the box walls
// left films 1e-16 thick between them, blocks that rounding made self-intersecting (INVALID).
// Films are dropped; the real blocks stay.
TEST(CandidateSets, FilmsThatRoundingLeavesOnATiltedFacetedTorusAreNoBlocks) {
  const Mesh torus =
      test::turned_and_back(shapes::torus({1.0, 0.6, 22, 14}), "75.546448,138.743248,70.221713");
  DecomposeOptions options;
  options.orientation = OrientationMode::none;
  options.candidate_sets = 1;
  const Decomposition d = decompose(torus, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_GT(d.blocks.stats.films, 0);
  const double film = film_thickness * bounding_box(torus).diagonal();
  for (const Block& b : d.blocks.blocks) EXPECT_GT(2 * b.volume, 1e3 * film * surface_area(b.mesh));
}

// The same torus turned: the orientation turns it back and snaps the coordinates rounding
// left a few ulps apart, so that its facets are flat again and no film arises.
TEST(CandidateSets, ATurnedFacetedTorusIsSnappedFlatInTheMillingFrame) {
  const Mesh torus = shapes::torus({1.0, 0.6, 22, 14});
  const Mesh turned = apply_rotation(torus, parse_rotation("75.546448,138.743248,70.221713"));
  DecomposeOptions options;
  options.candidate_sets = 1;
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.blocks.stats.films, 0);
  EXPECT_EQ(d.blocks.blocks.size(), 2U);
}

// Stairs turned and back, in their own frame: a riser lying (up to rounding) in a wall
// plane of a candidate box, its neighbours a few ulps outside, made a separate surface piece,
// and narrowing the box to it gave a flat box covering no face (SIGSEGV). Such a box now
// stays whole.
TEST(CandidateSets, ATurnedStaircaseIsOneBlock) {
  const Mesh stairs = test::turned_and_back(shapes::stairs({7, 0.5, 0.5, 1.0, 19}),
                                            "81.614109,346.426213,45.479124");
  DecomposeOptions options;
  options.orientation = OrientationMode::none;
  options.field.overhang_degrees = 1e-6;
  const Decomposition d = decompose(stairs, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.blocks.blocks.size(), 1U);
}

// A closed surface may hold cavities (the paper's only requirement is a closed surface): their
// walls are faces like any other, and blocks around them stay height fields.
TEST(Cavities, AHollowBoxIsTwoPocketedHalves) {
  const Mesh hollow =
      test::combined(test::cube(Vec3::Zero(), 3), test::inverted(test::cube(Vec3(1, 1, 1))));
  const Decomposition d = decompose(hollow, {});
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.blocks.blocks.size(), 2U);
  double volume = 0.0;
  for (const Block& b : d.blocks.blocks) volume += b.volume;
  EXPECT_NEAR(volume, 26.0, 1e-9);
}

TEST(Cavities, ABoxAroundATorusShapedCavityIsValid) {
  const Mesh ring = shapes::torus();
  const Box around = bounding_box(ring);
  const Mesh box = test::cube(around.lo - Vec3::Constant(0.5), around.extent().maxCoeff() + 1.0);
  const Decomposition d = decompose(test::combined(box, test::inverted(ring)), {});
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_NEAR(d.validation->total_block_relative, 1.0, 1e-6);
}

// The planes through a round cavity's extremes touch it at one point each; a block bounded
// by such a plane was pinched there, and no candidate set was valid (exit 4) before boxes were
// moved off those planes (grow/contacts.hpp).
TEST(Cavities, ASphereAroundASphericalCavityIsValid) {
  const Mesh hollow = shapes::hollow_sphere();
  const Decomposition d = decompose(hollow, {});
  EXPECT_EQ(d.candidates.stats.concave_contacts, 6);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
}

// A hollow sphere turned as in the bench's cavity sweep, decomposed from one candidate set
// (seed order `seed`) resolved at the snap distances given.
Decomposition decompose_turned_hollow_sphere(
    const shapes::HollowSphereOptions& shape, const std::string& rotation, std::uint64_t seed,
    std::vector<double> snap_distances = DecomposeOptions{}.snap_distances) {
  DecomposeOptions options;
  options.candidate_sets = 1;
  options.grow.random_seed = seed;
  options.snap_distances = std::move(snap_distances);
  return decompose(apply_rotation(shapes::hollow_sphere(shape), parse_rotation(rotation)), options);
}

// A turned hollow sphere (case 80 of the bench's cavity sweep): a triangle piece repeating a
// vertex where a cut passed through it gave a cap a constraint from a vertex to itself, which
// crashes CGAL's constrained triangulation (a segfault, its check being off in Release).
// Zero-length edges are left out of the caps now; this seed order was the one that crashed.
TEST(Cavities, ATurnedHollowSphereCutsWithoutCrashing) {
  const Decomposition d = decompose_turned_hollow_sphere({1.0, 0.757, 2}, "163,61,144", 11);
  ASSERT_TRUE(d.validation);
  EXPECT_GT(d.blocks.blocks.size(), 100U);
}

// A thin hollow sphere turned (cavity case 12 of the bench) whose cut blocks include one that
// rounding left with crossing faces: merging tried to corefine it with a neighbour, which
// looped for more than 10 minutes; such a block is left alone now and the merges finish.
TEST(Cavities, MergingLeavesACutBlockWithCrossingFacesAlone) {
  const Decomposition d = decompose_turned_hollow_sphere({1.0, 0.811, 1}, "325,306,105", 13, {1.0});
  ASSERT_TRUE(d.validation);
  EXPECT_GT(d.blocks.stats.merged, 100);
}

// A model with walls along the axes, turned in floating point: the orientation turns it back
// and snaps its walls flat, so it decomposes strictly (before, rounding tilted them so that
// no axis saw some faces, and the run stopped with exit 3).
TEST(CandidateSets, ATurnedModelWithWallsAlongTheAxesDecomposesStrictly) {
  const Mesh turned = apply_rotation(shapes::spiky_cube(), parse_rotation("17,-23,41"));
  const Decomposition d = decompose(turned, DecomposeOptions{});
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.validation->options.angle_tolerance_deg, 0.0);
}

// The same model turned and back, decomposed in its own frame: nothing is snapped there, no
// axis sees some faces; the error says so and what to do, and a 1e-6 degree overhang then
// decomposes it.
TEST(CandidateSets, AModelWhoseWallsRoundingTiltedGetsAHint) {
  const Mesh tilted = test::turned_and_back(shapes::spiky_cube(), "17,-23,41");
  DecomposeOptions strict;
  strict.orientation = OrientationMode::none;
  try {
    decompose(tilted, strict);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--overhang 1e-6"), std::string::npos) << error.what();
  }
  DecomposeOptions tolerant = strict;
  tolerant.field.overhang_degrees = 1e-6;
  const Decomposition d = decompose(tilted, tolerant);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
}

// A coarse blob turned at random (bench case "turned 14"): a sharp fold that no axis sees from
// both sides, which no strict decomposition into boxes can hold. The error names the least
// overhang angle (of a few) at which every such face has a valid box, and that angle works.
TEST(CandidateSets, ASharpFoldGetsAnOverhangAngleThatHoldsIt) {
  const Mesh turned = apply_rotation(shapes::blob({0.16, 12, 7130}), parse_rotation("237,324,119"));
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.blunt.rounds = 0;
  std::string message;
  try {
    decompose(turned, options);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& error) {
    message = error.what();
  }
  const std::string::size_type at = message.find("with --overhang ");
  ASSERT_NE(at, std::string::npos) << message;
  EXPECT_NE(message.find("--smooth"), std::string::npos) << message;
  EXPECT_NE(message.find("centred at ("), std::string::npos) << message;
  EXPECT_NE(message.find(") (milling frame)"), std::string::npos) << message;
  const double angle = std::stod(message.substr(at + 16));
  EXPECT_GT(angle, 0.0);
  options.field.overhang_degrees = angle;
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_EQ(d.validation->options.angle_tolerance_deg, angle);
}

// A coarse blob turned at random (bench case "turned 78") with one sharp fold. Refused without
// blunting; by default the few vertices around the fold are blunted, the blocks are valid for
// the restored surface, and what moved and the deviation left are reported.
TEST(Blunting, ASharpFoldIsBluntedAndTheDeviationReported) {
  const Mesh turned = test::folded_blob();
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.blunt.rounds = 0;
  EXPECT_THROW(decompose(turned, options), UnseedableFacesError);

  options.blunt = BluntOptions{};
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_TRUE(d.faithfulness);
  EXPECT_EQ(d.faithfulness->source, "blunted");
  const Blunting& b = d.faithfulness->blunting;
  EXPECT_GE(b.rounds, 1);
  EXPECT_LE(b.rounds, options.blunt.rounds);
  EXPECT_GE(b.folded_faces, 1);
  // Blunting is local: a few dozen of the blob's vertices, moved by a few hundredths of its
  // diagonal at most.
  EXPECT_GT(b.moved_vertices, 0);
  EXPECT_LT(b.moved_vertices, static_cast<int>(turned.vertices.size()) / 20);
  const double diagonal = bounding_box_diagonal(turned);
  EXPECT_GT(b.largest_move, 0.0);
  EXPECT_LT(b.largest_move, 0.05 * diagonal);
  EXPECT_LE(d.faithfulness->deviation.max_relative, 0.05);
  EXPECT_LT(d.faithfulness->deviation.mean_relative, 1e-3);
}

// With Taubin smoothing asked for, a fold the smoothing leaves (bench case "turned 313" after one
// iteration) is blunted on the smoothed copy.
TEST(Blunting, AFoldLeftBySmoothingIsBluntedOnTheSmoothedCopy) {
  const Mesh turned =
      apply_rotation(shapes::blob({0.16, 12, 61351}), parse_rotation("158,207,265"));
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.smooth.iterations = 1;
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_TRUE(d.faithfulness);
  EXPECT_EQ(d.faithfulness->source, "taubin+blunted");
  EXPECT_GE(d.faithfulness->blunting.rounds, 1);
  EXPECT_GE(d.faithfulness->blunting.folded_faces, 1);
}

// A smoothed mesh given with a fold in it (here the folded blob of "turned 78" itself) is
// blunted too, and the record says it was the given one.
TEST(Blunting, AGivenSmoothedMeshWithAFoldIsBlunted) {
  const Mesh turned = test::folded_blob();
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition d = decompose(turned, options, {}, nullptr, &turned);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_TRUE(d.faithfulness);
  EXPECT_EQ(d.faithfulness->source, "given+blunted");
  EXPECT_GE(d.faithfulness->blunting.rounds, 1);
}

// Walls that rounding tilted are no fold: blunting cannot straighten them, so it does not
// run, and the refusal keeps its hint for them.
TEST(Blunting, TiltedWallsAreNotBlunted) {
  const Mesh tilted = test::turned_and_back(shapes::spiky_cube(), "17,-23,41");
  DecomposeOptions options;
  options.orientation = OrientationMode::none;
  try {
    decompose(tilted, options);
    ADD_FAILURE() << "expected an UnseedableFacesError";
  } catch (const UnseedableFacesError& error) {
    EXPECT_EQ(error.leaning(), static_cast<int>(error.face_boxes().size()));
    EXPECT_EQ(std::string(error.what()).find("blunting"), std::string::npos) << error.what();
  }
}

// The spike's tip faces lie along the x axis exactly (a zero normal component) but fold by 45
// degrees: a fold, so blunting runs (before, they were taken for walls rounding tilted and
// refused at once; union 91 of the bench).
TEST(Blunting, AFoldOfFacesAlongAnAxisIsBlunted) {
  DecomposeOptions options;
  options.orientation = OrientationMode::none;
  try {
    decompose(test::diagonal_spike(), options);
    ADD_FAILURE() << "expected an UnseedableFacesError";
  } catch (const UnseedableFacesError& error) {
    EXPECT_EQ(error.leaning(), 0);
    EXPECT_NE(std::string(error.what()).find("blunting the folds"), std::string::npos)
        << error.what();
  }
}

// A fold one round of blunting does not round (a thin ear whose triangles are larger than its
// thickness, bench case "turned 14", which the second round rounds): with one round allowed,
// and no smoothing or one Taubin iteration to try after it, the first refusal is thrown with
// what was tried.
TEST(Blunting, AFoldThatStaysIsRefusedSayingWhatBluntingDid) {
  const Mesh turned = apply_rotation(shapes::blob({0.16, 12, 7130}), parse_rotation("237,324,119"));
  for (const std::vector<int>& smoothing : {std::vector<int>{}, std::vector<int>{1}}) {
    DecomposeOptions options;
    options.candidate_sets = 2;
    options.blunt.rounds = 1;
    options.blunt.smooth_iterations = smoothing;
    options.blunt.refine_levels = 0;
    try {
      decompose(turned, options);
      ADD_FAILURE() << "expected an UnseedableFacesError";
    } catch (const UnseedableFacesError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("; blunting the folds (1 round(s), "), std::string::npos) << message;
      EXPECT_NE(message.find("did not help"), std::string::npos) << message;
      const bool smoothed = message.find(
                                "; nor after smoothing the whole surface by 1 Taubin "
                                "iterations first") != std::string::npos;
      EXPECT_EQ(smoothed, !smoothing.empty()) << message;
      EXPECT_FALSE(error.face_boxes().empty());
    }
  }
}

// Whether `d` is valid and records how its surface was changed (the reason when not).
testing::AssertionResult valid_with_faithfulness(const Decomposition& d) {
  if (!d.validation) return testing::AssertionFailure() << "not validated";
  if (!d.validation->valid) return testing::AssertionFailure() << to_text(*d.validation);
  if (!d.faithfulness) return testing::AssertionFailure() << "no faithfulness record";
  return testing::AssertionSuccess();
}

// A thin blob whose rim blunting thins rather than rounds (6 rounds leave it): the whole
// surface is smoothed first, 2 iterations leaving the fold, 10 letting blunting hold it, and
// the record says so.
TEST(Blunting, AFoldBluntingAloneLeavesIsHeldAfterSmoothingTheSurface) {
  const Mesh turned = test::thin_blob(2369, "161,349,187");
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.blunt.refine_levels = 0;  // no split: its result in another frame may have fewer blocks
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(valid_with_faithfulness(d));
  EXPECT_EQ(d.faithfulness->source, "taubin+blunted");
  const Blunting& b = d.faithfulness->blunting;
  EXPECT_EQ(b.smooth_iterations, 10);
  EXPECT_GE(b.rounds, 1);
  EXPECT_GE(b.folded_faces, 1);
  EXPECT_LE(d.faithfulness->deviation.max_relative, 0.05);

  options.blunt.smooth_iterations.clear();
  EXPECT_THROW(decompose(turned, options), UnseedableFacesError);
}

// Where the smoothing alone holds the fold, nothing is blunted after it.
TEST(Blunting, AFoldTheSmoothingAloneHoldsIsNotBluntedAfterIt) {
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition d = decompose(test::thin_blob(3664, "216,144,72"), options);
  ASSERT_TRUE(valid_with_faithfulness(d));
  EXPECT_EQ(d.faithfulness->source, "taubin");
  EXPECT_EQ(d.faithfulness->blunting.smooth_iterations, 2);
  EXPECT_EQ(d.faithfulness->blunting.rounds, 0);
  EXPECT_TRUE(d.faithfulness->blunting.applied());
}

// A thin blob, turned, whose ear folds over its large triangles: blunting them thins the ear,
// smoothing the surface does not round the fold either; split first, the finer triangles round
// it where it is.
TEST(Blunting, AFoldBetweenLargeTrianglesIsHeldAfterSplittingThem) {
  const Mesh turned = test::coarse_eared_blob();
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(valid_with_faithfulness(d));
  const Blunting& b = d.faithfulness->blunting;
  EXPECT_GT(b.refined_faces, 0);
  EXPECT_EQ(b.smooth_iterations, 0);
  EXPECT_GE(b.rounds, 1);
  EXPECT_EQ(d.faithfulness->source, "blunted");
  EXPECT_LE(d.faithfulness->deviation.max_relative, options.blunt.refined_max_deviation);
  const nlohmann::json json = decomposition_json(d, options, "blob.obj");
  EXPECT_EQ(json["faithfulness"]["blunting"]["refined_faces"], b.refined_faces);
  EXPECT_EQ(json["options"]["blunt"]["refine_levels"], 2);

  // Without the split, or with its blocks held to a deviation they do not reach, the refusal
  // says what was tried (in the frame chosen, so that no other frame is tried).
  options.orientation = OrientationMode::given;
  options.rotation = d.rotation;
  for (const auto& [levels, deviation] : {std::pair{0, 0.02}, std::pair{2, 1e-6}}) {
    options.blunt.refine_levels = levels;
    options.blunt.refined_max_deviation = deviation;
    try {
      decompose(turned, options);
      ADD_FAILURE() << "expected an UnseedableFacesError, " << levels << " levels";
    } catch (const UnseedableFacesError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("; nor after smoothing the whole surface by 2 or 10"),
                std::string::npos)
          << message;
      const bool split = message.find(
                             "; nor after splitting the triangles around them 1-to-4 2 "
                             "times first") != std::string::npos;
      EXPECT_EQ(split, levels > 0) << message;
    }
  }
}

// A decimated bumpy sphere, crumpled at the scale of its triangles: with blunting held to one
// round, and neither smoothing nor splitting allowed, its folds are held by remeshing it, which
// smooths the crumples away. The deviation is measured from the input itself.
TEST(Blunting, CrumplesLeftAfterBluntingAreHeldOnTheRemeshedSurface) {
  const Mesh crumpled = test::decimated_bumpy_sphere();
  DecomposeOptions options = test::options_leaving_only_remeshing();
  const Decomposition d = decompose(crumpled, options);
  ASSERT_TRUE(valid_with_faithfulness(d));
  const Blunting& b = d.faithfulness->blunting;
  EXPECT_GT(b.remeshed_faces, 0);
  EXPECT_GT(b.folded_faces, 0);
  EXPECT_TRUE(b.applied());
  EXPECT_EQ(d.faithfulness->source.rfind("remeshed", 0), 0U) << d.faithfulness->source;
  EXPECT_EQ(d.faithfulness->deviation.max_relative,
            surface_deviation(d.solid, crumpled, options.deviation).max_relative);
  EXPECT_LE(d.faithfulness->deviation.max_relative, options.blunt.refined_max_deviation);
  EXPECT_GT(d.faithfulness->smoothed_deviation.max_relative, 0.0);
  const nlohmann::json json = decomposition_json(d, options, "crumpled.obj");
  EXPECT_EQ(json["faithfulness"]["blunting"]["remeshed_faces"], b.remeshed_faces);
  EXPECT_EQ(json["options"]["blunt"]["remesh_iterations"], 3);

  // Without remeshing, the refusal says what was tried; with its blocks held to a deviation
  // they do not reach, too.
  for (const auto& [iterations, deviation] : {std::pair{0, 0.05}, std::pair{3, 0.01}}) {
    options.blunt.remesh_iterations = iterations;
    options.blunt.refined_max_deviation = deviation;
    try {
      decompose(crumpled, options);
      ADD_FAILURE() << "expected an UnseedableFacesError, " << iterations << " iterations";
    } catch (const UnseedableFacesError& error) {
      const std::string message = error.what();
      const bool remeshed = message.find("; nor after remeshing the surface isotropically first") !=
                            std::string::npos;
      EXPECT_EQ(remeshed, iterations > 0) << message;
    }
  }
}

// Blocks of a blunted surface farther from the input than refined_max_deviation give way to
// closer ones: here, in the frame chosen, those of the surface split around the fold and
// blunted, which are closer though not within the limit, and which the remeshed surface does
// not beat. The closest is kept: never a farther one, and no refusal.
TEST(Blunting, BluntedBlocksTooFarFromTheInputGiveWayToCloserOnes) {
  const Mesh turned = test::folded_blob();
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition first = decompose(turned, options);
  ASSERT_TRUE(valid_with_faithfulness(first));
  const double deviation = first.faithfulness->deviation.max_relative;
  ASSERT_GT(deviation, 0.0);
  ASSERT_EQ(first.faithfulness->blunting.refined_faces, 0);

  options.orientation = OrientationMode::given;
  options.rotation = first.rotation;
  options.blunt.refined_max_deviation = 0.6 * deviation;
  const Decomposition d = decompose(turned, options);
  ASSERT_TRUE(valid_with_faithfulness(d));
  const double closer = d.faithfulness->deviation.max_relative;
  EXPECT_LT(closer, deviation);
  EXPECT_GT(closer, options.blunt.refined_max_deviation);
  EXPECT_GT(d.faithfulness->blunting.refined_faces, 0);
  bool far_one_found = false;
  for (const OrientationTrial& t : d.orientation_trials) {
    if (!t.completed || !t.valid) continue;
    EXPECT_GE(t.deviation, closer);
    far_one_found = far_one_found || t.deviation == deviation;
  }
  EXPECT_TRUE(far_one_found);
  EXPECT_EQ(d.orientation_trials[d.chosen_trial].deviation, closer);
  const nlohmann::json json = decomposition_json(d, options, "blob.obj");
  EXPECT_EQ(json["orientation_candidates"][d.chosen_trial]["deviation"], closer);
}

// Where splitting the triangles around a fold holds it (two tori crossing), nothing is blunted:
// the blocks are those of the input's own solid, over finer triangles there.
TEST(Blunting, AFoldTheSplitTrianglesHoldIsNotBlunted) {
  const Mesh tori = test::crossed_tori();
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition d = decompose(tori, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  EXPECT_FALSE(d.faithfulness);
  EXPECT_GT(d.solid.faces.size(), tori.faces.size());
  EXPECT_NEAR(signed_volume(d.solid), signed_volume(tori), 1e-9 * signed_volume(tori));
  ASSERT_GE(d.orientation_trials.size(), 2U);
  EXPECT_FALSE(d.orientation_trials.front().completed);  // the input's triangles do not hold it
  EXPECT_FALSE(d.orientation_trials[d.chosen_trial].blunted);

  // Without blunting (--no-blunt) the input's triangles are taken as they are: refused.
  options.blunt.rounds = 0;
  EXPECT_THROW(decompose(tori, options), UnseedableFacesError);
}

// DecomposeOptions::simplify on the icosphere with noise: smoothed, it takes fewer blocks than as
// it is, and the details restored leave it within the deviation allowed; allowed less than
// smoothing leaves, the input as it is is kept.
TEST(Simplify, KeepsTheFewestBlocksWithinTheDeviationAllowed) {
  const Mesh noisy = shapes::noisy_sphere();
  DecomposeOptions options;
  options.candidate_sets = 2;
  const Decomposition as_is = decompose(noisy, options);
  ASSERT_TRUE(as_is.simplify_trials.empty());
  options.simplify.max_deviation = 0.02;
  const Decomposition d = decompose(noisy, options);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid) << to_text(*d.validation);
  ASSERT_EQ(d.simplify_trials.size(), 1 + options.simplify.scales.size());
  EXPECT_EQ(d.simplify_trials[0].iterations, 0);
  EXPECT_EQ(d.simplify_trials[0].blocks, static_cast<int>(as_is.blocks.blocks.size()));
  const SimplifyTrial& kept = d.simplify_trials[d.chosen_simplify_trial];
  EXPECT_GT(kept.iterations, 0);
  EXPECT_LT(d.blocks.blocks.size(), as_is.blocks.blocks.size());
  EXPECT_EQ(kept.blocks, static_cast<int>(d.blocks.blocks.size()));
  ASSERT_TRUE(d.faithfulness);
  EXPECT_EQ(d.faithfulness->source, "taubin");
  EXPECT_EQ(kept.deviation, d.faithfulness->deviation.max_relative);
  EXPECT_GT(kept.deviation, 0.0);
  EXPECT_LE(kept.deviation, 0.02);
  const double edges_across = bounding_box_diagonal(noisy) / mean_edge_length(noisy);
  for (std::size_t i = 1; i < d.simplify_trials.size(); ++i) {
    const SimplifyTrial& t = d.simplify_trials[i];
    EXPECT_EQ(t.scale, options.simplify.scales[i - 1]);
    EXPECT_EQ(t.iterations, std::lround(t.scale * edges_across * edges_across));
    if (t.valid && t.deviation <= 0.02) {
      EXPECT_GE(t.blocks, kept.blocks) << i;
    }
  }

  options.simplify.max_deviation = 0.1 * kept.deviation;
  const Decomposition exact = decompose(noisy, options);
  EXPECT_EQ(exact.chosen_simplify_trial, 0);
  // The first scale's blocks lie too far: the stronger ones are not tried.
  ASSERT_EQ(exact.simplify_trials.size(), 2U);
  EXPECT_GT(exact.simplify_trials[1].deviation, options.simplify.max_deviation);
  EXPECT_FALSE(exact.faithfulness);
  EXPECT_EQ(exact.blocks.blocks.size(), as_is.blocks.blocks.size());
}

TEST(Simplify, NoSmoothingIsTriedAfterASingleBlock) {
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.simplify.max_deviation = 0.02;
  const Decomposition d = decompose(shapes::box(), options);
  ASSERT_EQ(d.simplify_trials.size(), 1U);
  EXPECT_EQ(d.simplify_trials[0].blocks, 1);
  EXPECT_EQ(d.chosen_simplify_trial, 0);
  EXPECT_FALSE(d.faithfulness);
  ASSERT_TRUE(d.validation);
  EXPECT_TRUE(d.validation->valid);
}

// Scales that come to the same iteration count (as the 10000 cap makes them on a dense mesh)
// are decomposed once.
TEST(Simplify, ScalesOfTheSameCountRunOnce) {
  DecomposeOptions options;
  options.candidate_sets = 1;
  options.simplify.max_deviation = 0.02;
  options.simplify.scales = {0.1, 0.1};
  const Decomposition d = decompose(shapes::noisy_sphere(), options);
  ASSERT_EQ(d.simplify_trials.size(), 2U);
  EXPECT_EQ(d.simplify_trials[1].scale, 0.1);
  EXPECT_TRUE(d.simplify_trials[1].completed);
}

TEST(Simplify, RejectsOptionsOutOfRangeAndOtherSmoothing) {
  const Mesh box = shapes::box();
  const auto rejected = [&](const std::function<void(DecomposeOptions&)>& change,
                            const Mesh* smoothed = nullptr) {
    DecomposeOptions options;
    options.simplify.max_deviation = 0.01;
    change(options);
    EXPECT_THROW(decompose(box, options, {}, nullptr, smoothed), UsageError);
  };
  rejected([](DecomposeOptions& o) { o.simplify.max_deviation = -0.01; });
  rejected([](DecomposeOptions& o) { o.simplify.max_deviation = 1.5; });
  rejected([](DecomposeOptions& o) { o.simplify.scales = {}; });
  rejected([](DecomposeOptions& o) { o.simplify.scales = {0.1, 0.0}; });
  rejected([](DecomposeOptions& o) { o.simplify.scales = {1.5}; });
  rejected([](DecomposeOptions& o) { o.simplify.scales.assign(7, 0.1); });
  rejected([](DecomposeOptions& o) { o.simplify.mu = -0.4; });
  rejected([](DecomposeOptions& o) { o.smooth.iterations = 5; });
  rejected([](DecomposeOptions& o) { o.stop_after_boxes = true; });
  rejected([](DecomposeOptions&) {}, &box);
}

TEST(Blunting, RejectsOptionsOutOfRange) {
  DecomposeOptions options;
  options.blunt.rounds = 11;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.steps = 0;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.smooth_iterations = {2, 0};
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt.smooth_iterations = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.refine_levels = 4;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.refined_rounds = 0;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.refined_max_deviation = 0.0;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
  options.blunt = BluntOptions{};
  options.blunt.remesh_iterations = 21;
  EXPECT_THROW(decompose(shapes::box(), options), UsageError);
}

TEST(CandidateSets, RejectsCountsOutOfRange) {
  const Mesh mesh = shapes::box();
  EXPECT_THROW(decompose(mesh, with_candidate_sets(0)), UsageError);
  EXPECT_THROW(decompose(mesh, with_candidate_sets(65)), UsageError);
  for (int count : {0, 65}) {
    DecomposeOptions options = with_candidate_sets(2);
    options.merged_sets = count;
    EXPECT_THROW(decompose(mesh, options), UsageError) << count;
    options.merged_sets = 2;
    options.cut_sets = count;
    EXPECT_THROW(decompose(mesh, options), UsageError) << count;
  }
  for (int count : {-1, 65}) {
    DecomposeOptions options = with_candidate_sets(2);
    options.converged_sets = count;
    EXPECT_THROW(decompose(mesh, options), UsageError) << count;
  }
  const std::vector<std::vector<double>> bad_snaps = {
      {}, {1, 2, 3, 4, 5, 6, 7, 8, 9}, {1, -0.5}, {101}, {std::nan("")}};
  for (const std::vector<double>& snaps : bad_snaps) {
    DecomposeOptions options = with_candidate_sets(2);
    options.snap_distances = snaps;
    EXPECT_THROW(decompose(mesh, options), UsageError) << snaps.size();
  }
}

TEST(CandidateSets, EachSetKeepsTheSnapDistancePromisingTheFewestBlocks) {
  // Resolving each set once per snap distance keeps, set by set, the resolution that one of
  // those distances alone would give with the fewest promised blocks (the first on ties).
  const Mesh mesh = shapes::blob();
  const auto decompose_with = [&](const std::vector<double>& distances) {
    DecomposeOptions options = with_candidate_sets(3);
    options.cut_sets = 1;
    options.merged_sets = 1;
    options.snap_distances = distances;
    return decompose(mesh, options);
  };
  const std::vector<double> distances = {1, 3, 6};
  const Decomposition all = decompose_with(distances);
  std::vector<Decomposition> alone;
  alone.reserve(distances.size());
  for (double d : distances) alone.push_back(decompose_with({d}));
  ASSERT_TRUE(all.validation && all.validation->valid);
  const double spacing = alone[0].candidate_set_trials[0].snap_distance;
  ASSERT_GT(spacing, 0.0);
  int kept_other_than_first = 0;
  for (std::size_t k = 0; k < all.candidate_set_trials.size(); ++k) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < alone.size(); ++i) {
      const CandidateSetTrial& t = alone[i].candidate_set_trials[k];
      EXPECT_DOUBLE_EQ(t.snap_distance, distances[i] * spacing);
      if (t.promised_blocks < alone[best].candidate_set_trials[k].promised_blocks) best = i;
    }
    const CandidateSetTrial& kept = all.candidate_set_trials[k];
    EXPECT_EQ(kept.promised_blocks, alone[best].candidate_set_trials[k].promised_blocks) << k;
    EXPECT_DOUBLE_EQ(kept.snap_distance, distances[best] * spacing) << k;
    kept_other_than_first += best > 0 ? 1 : 0;
  }
  EXPECT_GT(kept_other_than_first, 0);  // the blob's sets do not all keep the first distance
  DecomposeOptions options;
  options.snap_distances = distances;
  const nlohmann::json json = decomposition_json(all, options, "blob.obj");
  EXPECT_EQ(json["options"]["snap_distances_grid_units"], nlohmann::json(distances));
  EXPECT_DOUBLE_EQ(json["candidate_sets"][0]["snap_distance"].get<double>(),
                   all.candidate_set_trials[0].snap_distance);
}

TEST(BlockMerging, RejectsASplitThresholdOutOfRange) {
  const Mesh mesh = shapes::box();
  for (double fraction : {-0.1, 1.5, std::nan("")}) {
    DecomposeOptions options;
    options.split_below = fraction;
    EXPECT_THROW(decompose(mesh, options), UsageError) << fraction;
  }
}

TEST(BlockMerging, MergingNeverAddsBlocksAndKeepsTheResultValid) {
  // The blob's resolution leaves slivers; merging and splitting them must only remove blocks.
  const Mesh mesh = shapes::blob();
  DecomposeOptions apart;
  apart.orientation = OrientationMode::none;
  apart.candidate_sets = 1;
  apart.merge_blocks = false;
  DecomposeOptions merged = apart;
  merged.merge_blocks = true;
  const Decomposition a = decompose(mesh, apart);
  const Decomposition m = decompose(mesh, merged);
  ASSERT_TRUE(a.validation && m.validation);
  EXPECT_TRUE(a.validation->valid);
  EXPECT_TRUE(m.validation->valid) << to_text(*m.validation);
  EXPECT_EQ(a.blocks.stats.merged, 0);
  EXPECT_GT(m.blocks.stats.merged, 0);
  EXPECT_EQ(m.blocks.blocks.size() + m.blocks.stats.merged, a.blocks.blocks.size());
  EXPECT_GE(m.validation->smallest_block_volume, a.validation->smallest_block_volume);
}

}  // namespace
}  // namespace hfb
