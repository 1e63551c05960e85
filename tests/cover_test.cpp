#include "hfb/cover/cover.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "hfb/core/error.hpp"
#include "hfb/cover/greedy.hpp"
#include "hfb/cover/local_search.hpp"
#include "hfb/cover/reduce.hpp"
#include "hfb/cover/set_cover.hpp"

namespace hfb {
namespace {

SetCoverProblem make_problem(int elements, std::vector<std::vector<int>> sets,
                             std::vector<double> preference = {}) {
  return SetCoverProblem{elements, std::move(sets), std::move(preference)};
}

ReducedProblem reduce(const SetCoverProblem& problem, const std::vector<int>& quality = {}) {
  const std::vector<int> q = quality.empty() ? std::vector<int>(problem.sets.size(), 0) : quality;
  return reduce_cover(transpose(problem.sets, problem.element_count),
                      static_cast<int>(problem.sets.size()), q, true);
}

// Independent check: every element lies in a chosen set; chosen is increasing and in range.
::testing::AssertionResult is_cover(const SetCoverProblem& problem,
                                    const std::vector<int>& chosen) {
  std::vector<char> covered(problem.element_count, 0);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (chosen[i] < 0 || chosen[i] >= static_cast<int>(problem.sets.size())) {
      return ::testing::AssertionFailure() << "set index " << chosen[i] << " out of range";
    }
    if (i > 0 && chosen[i - 1] >= chosen[i]) {
      return ::testing::AssertionFailure() << "chosen sets are not strictly increasing";
    }
    for (int e : problem.sets[chosen[i]]) covered[e] = 1;
  }
  for (int e = 0; e < problem.element_count; ++e) {
    if (!covered[e]) return ::testing::AssertionFailure() << "element " << e << " uncovered";
  }
  return ::testing::AssertionSuccess();
}

// Random sets, each element in each set with probability `density`; an element in no set is
// then added to a random one.
SetCoverProblem random_problem(int elements, int sets, double density, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SetCoverProblem problem;
  problem.element_count = elements;
  problem.sets.resize(sets);
  std::vector<char> covered(elements, 0);
  for (auto& set : problem.sets) {
    for (int e = 0; e < elements; ++e) {
      if (unit(rng) < density) {
        set.push_back(e);
        covered[e] = 1;
      }
    }
  }
  for (int e = 0; e < elements; ++e) {
    if (covered[e]) continue;
    auto& set = problem.sets[rng() % sets];
    set.insert(std::upper_bound(set.begin(), set.end(), e), e);
  }
  for (int s = 0; s < sets; ++s) problem.preference.push_back(unit(rng));
  return problem;
}

int quantised(double preference, int steps) {
  return static_cast<int>(std::lround(preference * steps));
}

struct BruteForce {
  int count = 0;
  int quality_sum = 0;  ///< best sum of quantised preferences among the covers of that count
};

// Enumerates every subset (at most ~20 sets, 32 elements).
BruteForce brute_force(const SetCoverProblem& problem, int steps) {
  const int n = static_cast<int>(problem.sets.size());
  std::vector<std::uint32_t> masks(n, 0);
  for (int s = 0; s < n; ++s) {
    for (int e : problem.sets[s]) masks[s] |= std::uint32_t{1} << e;
  }
  const std::uint32_t all = problem.element_count == 32
                                ? ~std::uint32_t{0}
                                : (std::uint32_t{1} << problem.element_count) - 1;
  BruteForce best{n + 1, 0};
  for (std::uint32_t subset = 0; subset < (std::uint32_t{1} << n); ++subset) {
    std::uint32_t union_mask = 0;
    int count = 0, quality = 0;
    for (int s = 0; s < n; ++s) {
      if (!(subset >> s & 1)) continue;
      union_mask |= masks[s];
      ++count;
      quality += problem.preference.empty() ? 0 : quantised(problem.preference[s], steps);
    }
    if (union_mask != all) continue;
    if (count < best.count || (count == best.count && quality > best.quality_sum)) {
      best = {count, quality};
    }
  }
  return best;
}

int quality_sum(const SetCoverProblem& problem, const std::vector<int>& chosen, int steps) {
  int sum = 0;
  for (int s : chosen) sum += quantised(problem.preference[s], steps);
  return sum;
}

// ---------------------------------------------------------------------------------------------
// Reductions on hand-built instances.

TEST(CoverReduce, MergesIdenticalRows) {
  // Elements 0,1 lie in {A,B}; 2,3 in {A,C}; 4,5 in {B,C}: three distinct rows, none implied.
  // Set 3 is empty.
  const ReducedProblem r = reduce(make_problem(6, {{0, 1, 2, 3}, {0, 1, 4, 5}, {2, 3, 4, 5}, {}}));
  EXPECT_EQ(r.stats.elements, 6);
  EXPECT_EQ(r.stats.sets, 4);
  EXPECT_EQ(r.stats.nonzeros, 12);
  EXPECT_EQ(r.stats.identical_rows, 3);
  EXPECT_EQ(r.stats.dominated_rows, 0);
  EXPECT_EQ(r.stats.dominated_columns, 0);
  EXPECT_EQ(r.stats.empty_columns, 1);
  EXPECT_EQ(r.stats.forced_columns, 0);
  EXPECT_EQ(r.stats.rows, 3);
  EXPECT_EQ(r.stats.columns, 3);
  EXPECT_EQ(r.stats.reduced_nonzeros, 6);
  EXPECT_EQ(r.columns, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(r.forced.empty());
}

TEST(CoverReduce, DropsDominatedRows) {
  // Element 3 lies in all of A, B, C: covering element 0 ({A,B}) already covers it.
  const ReducedProblem r = reduce(make_problem(4, {{0, 2, 3}, {0, 1, 3}, {1, 2, 3}}));
  EXPECT_EQ(r.stats.identical_rows, 0);
  EXPECT_EQ(r.stats.dominated_rows, 1);
  EXPECT_EQ(r.stats.dominated_columns, 0);
  EXPECT_EQ(r.stats.rows, 3);
  EXPECT_EQ(r.stats.columns, 3);
  EXPECT_EQ(r.stats.rounds, 2);  // the second pass changes nothing
}

TEST(CoverReduce, DropsDominatedColumnsUnlessTheyArePreferred) {
  // D = {0} is a subset of A = {0,1} and of B = {0,2}.
  const SetCoverProblem problem = make_problem(3, {{0, 1}, {0, 2}, {1, 2}, {0}});
  const ReducedProblem plain = reduce(problem);
  EXPECT_EQ(plain.stats.dominated_columns, 1);
  EXPECT_EQ(plain.stats.rows, 3);
  EXPECT_EQ(plain.columns, (std::vector<int>{0, 1, 2}));
  // Preferred over A and B, D may be part of the best tie-break: it stays.
  const ReducedProblem preferred = reduce(problem, {5, 5, 5, 9});
  EXPECT_EQ(preferred.stats.dominated_columns, 0);
  EXPECT_EQ(preferred.columns, (std::vector<int>{0, 1, 2, 3}));
  // Preferred over A only, B still dominates it.
  const ReducedProblem partly = reduce(problem, {5, 9, 5, 7});
  EXPECT_EQ(partly.stats.dominated_columns, 1);
  EXPECT_EQ(partly.columns, (std::vector<int>{0, 1, 2}));
}

TEST(CoverReduce, KeepsExactlyOneOfIdenticalColumns) {
  // A and B are the same set; C and D make every row need two of them.
  const SetCoverProblem problem = make_problem(3, {{0, 1}, {0, 1}, {1, 2}, {0, 2}});
  const ReducedProblem equal = reduce(problem);
  EXPECT_EQ(equal.stats.dominated_columns, 1);
  EXPECT_EQ(equal.stats.dominated_rows, 0);
  EXPECT_EQ(equal.columns, (std::vector<int>{0, 2, 3}));  // the lower index stays
  const ReducedProblem second_preferred = reduce(problem, {1, 2, 0, 0});
  EXPECT_EQ(second_preferred.columns, (std::vector<int>{1, 2, 3}));
}

TEST(CoverReduce, FixesForcedColumnsAndCascades) {
  // Element 0 lies only in A, which covers 0, 1, 2 (rows 1 and 2 are implied by row 0).
  // B = {3} and D = {4} are subsets of C = {3,4}; then C is forced too.
  const ReducedProblem r = reduce(make_problem(5, {{0, 1, 2}, {2, 3}, {3, 4}, {1, 4}}));
  EXPECT_EQ(r.stats.dominated_rows, 2);
  EXPECT_EQ(r.stats.dominated_columns, 2);
  EXPECT_EQ(r.stats.forced_columns, 2);
  EXPECT_EQ(r.stats.rows_covered_by_forced, 3);
  EXPECT_EQ(r.stats.rows, 0);
  EXPECT_EQ(r.stats.columns, 0);
  EXPECT_EQ(r.stats.rounds, 2);
  EXPECT_EQ(r.forced, (std::vector<int>{0, 2}));
}

TEST(CoverReduce, WithoutReductionTheProgramIsUnchanged) {
  const SetCoverProblem problem = make_problem(3, {{0, 1}, {0, 1}, {1, 2}, {0}});
  const ReducedProblem r = reduce_cover(transpose(problem.sets, 3), 4, {0, 0, 0, 0}, false);
  EXPECT_EQ(r.stats.rows, 3);
  EXPECT_EQ(r.stats.columns, 4);
  EXPECT_EQ(r.stats.reduced_nonzeros, 7);
  EXPECT_EQ(r.stats.rounds, 0);
  EXPECT_TRUE(r.forced.empty());
}

TEST(CoverReduce, ReducedProgramHasTheSameOptimum) {
  const int steps = 1000;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const SetCoverProblem problem = random_problem(12, 10, 0.2 + 0.03 * (seed % 10), seed);
    std::vector<int> quality;
    for (double p : problem.preference) quality.push_back(quantised(p, steps));
    const ReducedProblem r = reduce(problem, quality);
    // Brute force over the reduced columns plus the forced ones.
    SetCoverProblem restricted = problem;
    std::vector<char> allowed(problem.sets.size(), 0);
    for (int s : r.columns) allowed[s] = 1;
    for (int s : r.forced) allowed[s] = 1;
    for (std::size_t s = 0; s < problem.sets.size(); ++s) {
      if (!allowed[s]) restricted.sets[s].clear();
    }
    const BruteForce full = brute_force(problem, steps);
    const BruteForce reduced = brute_force(restricted, steps);
    ASSERT_EQ(reduced.count, full.count) << "seed " << seed;
    ASSERT_EQ(reduced.quality_sum, full.quality_sum) << "seed " << seed;
  }
}

bool includes(const std::vector<int>& big, const std::vector<int>& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

TEST(CoverReduce, ReachesAFixpoint) {
  // Pairwise checks of every rule on the result: nothing is left to reduce.
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const SetCoverProblem problem = random_problem(60, 30, 0.04 + 0.02 * (seed % 6), seed);
    std::vector<int> quality;
    for (double p : problem.preference) quality.push_back(quantised(p, 10));  // many ties
    const ReducedProblem r = reduce(problem, quality);
    const int columns = static_cast<int>(r.columns.size());
    const std::vector<std::vector<int>> column_rows = transpose(r.rows, columns);
    for (std::size_t a = 0; a < r.rows.size(); ++a) {
      ASSERT_GE(r.rows[a].size(), 2u) << "seed " << seed << ": a row with a single set";
      for (std::size_t b = 0; b < r.rows.size(); ++b) {
        ASSERT_TRUE(a == b || !includes(r.rows[b], r.rows[a]))
            << "seed " << seed << ": row " << b << " is implied by row " << a;
      }
    }
    for (int a = 0; a < columns; ++a) {
      ASSERT_FALSE(column_rows[a].empty()) << "seed " << seed;
      for (int b = 0; b < columns; ++b) {
        const bool dominated = a != b && includes(column_rows[b], column_rows[a]) &&
                               quality[r.columns[b]] >= quality[r.columns[a]];
        ASSERT_FALSE(dominated) << "seed " << seed << ": set " << r.columns[a]
                                << " is dominated by set " << r.columns[b];
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Greedy start.

TEST(CoverGreedy, IsAnIrredundantCover) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const SetCoverProblem problem = random_problem(200, 60, 0.03, seed);
    const std::vector<int> quality(problem.sets.size(), 0);
    const std::vector<int> chosen = greedy_cover(problem.sets, problem.element_count, quality);
    ASSERT_TRUE(is_cover(problem, chosen)) << "seed " << seed;
    // Every chosen set covers some element no other chosen set covers.
    std::vector<int> count(problem.element_count, 0);
    for (int s : chosen) {
      for (int e : problem.sets[s]) ++count[e];
    }
    for (int s : chosen) {
      const bool needed = std::any_of(problem.sets[s].begin(), problem.sets[s].end(),
                                      [&](int e) { return count[e] == 1; });
      EXPECT_TRUE(needed) << "seed " << seed << ": set " << s << " is redundant";
    }
  }
}

TEST(CoverGreedy, RedundancyPassRepairsTheClassicTrap) {
  // Greedy takes the big middle set first, then needs sets 0 and 1, which cover it.
  const SetCoverProblem problem = make_problem(6, {{0, 1, 2}, {3, 4, 5}, {1, 2, 3, 4}, {0}, {5}});
  const std::vector<int> chosen = greedy_cover(problem.sets, 6, std::vector<int>(5, 0));
  EXPECT_EQ(chosen, (std::vector<int>{0, 1}));
  std::vector<int> with_middle = {0, 1, 2};
  remove_redundant(with_middle, problem.sets, 6, std::vector<int>(5, 0));
  EXPECT_EQ(with_middle, (std::vector<int>{0, 1}));
}

TEST(CoverGreedy, SwapsImproveTheTieBreak) {
  // Sets: A = {0,1}, B = {2}, C = {1,2}, D = {0,1}. D replaces A (higher quality, covers what
  // only A covers); C does not replace B (lower quality).
  const std::vector<std::vector<int>> sets = {{0, 1}, {2}, {1, 2}, {0, 1}};
  const std::vector<int> quality = {1, 5, 1, 9};
  std::vector<int> chosen = {0, 1};
  improve_by_swaps(chosen, sets, transpose(sets, 3), quality);
  EXPECT_EQ(chosen, (std::vector<int>{1, 3}));
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const SetCoverProblem problem = random_problem(40, 25, 0.1, seed);
    std::vector<int> q;
    for (double p : problem.preference) q.push_back(quantised(p, 1000));
    std::vector<int> cover = greedy_cover(problem.sets, 40, std::vector<int>(25, 0));
    const std::size_t size = cover.size();
    const int before = quality_sum(problem, cover, 1000);
    improve_by_swaps(cover, problem.sets, transpose(problem.sets, 40), q);
    ASSERT_TRUE(is_cover(problem, cover)) << "seed " << seed;
    EXPECT_EQ(cover.size(), size);
    EXPECT_GE(quality_sum(problem, cover, 1000), before);
  }
}

// ---------------------------------------------------------------------------------------------
// Local search from the greedy cover.

// The classic trap of the greedy: two rows of 2 + 4 + ... + 2^k columns, the rows are the
// optimum (sets 0 and 1), and the blocks of 2, 4, ..., 2^k columns across both rows are each
// larger than what is left of a row when the greedy takes them, largest first: k sets.
SetCoverProblem greedy_trap(int k) {
  const int columns = (1 << (k + 1)) - 2;
  SetCoverProblem problem;
  problem.element_count = 2 * columns;
  problem.sets.resize(2);
  for (int c = 0; c < columns; ++c) {
    problem.sets[0].push_back(c);
    problem.sets[1].push_back(columns + c);
  }
  for (int first = 0, width = 2; first < columns; first += width, width *= 2) {
    std::vector<int> block;
    for (int c = first; c < first + width; ++c) block.push_back(c);
    for (int c = first; c < first + width; ++c) block.push_back(columns + c);
    problem.sets.push_back(block);
  }
  return problem;
}

TEST(CoverLocalSearch, ShrinksTheGreedyCoverOutOfTheClassicTrap) {
  const SetCoverProblem problem = greedy_trap(5);
  const std::vector<int> quality(problem.sets.size(), 0);
  const std::vector<int> greedy = greedy_cover(problem.sets, problem.element_count, quality);
  ASSERT_EQ(greedy.size(), 5U);  // the trap works: the search has something to do
  const auto rows = transpose(problem.sets, problem.element_count);
  const std::vector<int> shrunk = shrink_cover(greedy, problem.sets, rows);
  EXPECT_EQ(shrunk, (std::vector<int>{0, 1}));
  // Counted work, not time: the same answer every time; none at all leaves the start.
  EXPECT_EQ(shrink_cover(greedy, problem.sets, rows), shrunk);
  EXPECT_EQ(shrink_cover(greedy, problem.sets, rows, {.work = 0}), greedy);
}

TEST(CoverLocalSearch, FindsTheOptimumOfSmallInstancesAndStopsAtTheBound) {
  int improved = 0;  // instances where the greedy cover is not optimal
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const SetCoverProblem problem = random_problem(24, 18, 0.1 + 0.02 * (seed % 10), seed);
    const std::vector<int> greedy =
        greedy_cover(problem.sets, problem.element_count, std::vector<int>(18, 0));
    const auto rows = transpose(problem.sets, problem.element_count);
    const int optimum = brute_force(make_problem(24, problem.sets), 1).count;
    const std::vector<int> shrunk = shrink_cover(greedy, problem.sets, rows, {.work = 200'000});
    ASSERT_TRUE(is_cover(problem, shrunk)) << "seed " << seed;
    EXPECT_EQ(static_cast<int>(shrunk.size()), optimum) << "seed " << seed;
    improved += static_cast<int>(greedy.size()) > optimum ? 1 : 0;
    // A bound no smaller than the start ends the search before its first step.
    const LocalSearchOptions bounded{.lower_bound = static_cast<int>(greedy.size())};
    EXPECT_EQ(shrink_cover(greedy, problem.sets, rows, bounded), greedy) << "seed " << seed;
  }
  EXPECT_GE(improved, 10);
}

TEST(CoverGreedy, DisjointRowsBound) {
  // Fewest columns first: {2}, then {0,1}, then {3,4}; {0,2} shares columns with both.
  EXPECT_EQ(disjoint_rows_bound({{0, 1}, {2}, {0, 2}, {3, 4}}, 5), 3);
  EXPECT_EQ(disjoint_rows_bound({{0, 1}, {1, 2}, {0, 2}}, 3), 1);  // the optimum is 2
  EXPECT_EQ(disjoint_rows_bound({}, 0), 0);
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const SetCoverProblem problem = random_problem(12, 10, 0.15 + 0.03 * (seed % 10), seed);
    const int bound = disjoint_rows_bound(transpose(problem.sets, 12), 10);
    ASSERT_LE(bound, brute_force(make_problem(12, problem.sets), 1).count) << "seed " << seed;
  }
}

// ---------------------------------------------------------------------------------------------
// Whole solver.

TEST(CoverSolve, MatchesBruteForceOnSmallRandomInstances) {
  struct Setting {
    const char* name;
    CoverOptions options;
  };
  CoverOptions reduced, raw, count_only, bare;
  raw.reduce = false;
  count_only.tie_break = false;
  count_only.reduce = false;
  bare.driver = CbcDriver::branch_and_bound;
  bare.reduce = false;
  const std::vector<Setting> settings = {
      {"reduced", reduced}, {"raw", raw}, {"count only", count_only}, {"bare", bare}};
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    const SetCoverProblem problem = random_problem(12, 10, 0.15 + 0.03 * (seed % 10), seed);
    for (const Setting& setting : settings) {
      const CoverOptions& options = setting.options;
      const BruteForce best = brute_force(
          options.tie_break ? problem : make_problem(12, problem.sets), options.preference_steps);
      const CoverResult result = choose_cover(problem, options);
      ASSERT_TRUE(is_cover(problem, result.chosen)) << setting.name << ", seed " << seed;
      ASSERT_EQ(result.status, CoverStatus::optimal) << setting.name << ", seed " << seed;
      ASSERT_EQ(static_cast<int>(result.chosen.size()), best.count)
          << setting.name << ", seed " << seed;
      ASSERT_EQ(result.lower_bound, best.count) << setting.name << ", seed " << seed;
      EXPECT_EQ(result.gap, 0.0);
      if (options.tie_break) {
        ASSERT_EQ(quality_sum(problem, result.chosen, options.preference_steps), best.quality_sum)
            << setting.name << ", seed " << seed;
      }
    }
  }
}

TEST(CoverSolve, TieBreakPrefersLargerSetsButNeverMoreSets) {
  // Two covers with two sets: {0,1} (preference sum 0.2) and {2,3} (0.8). The singletons 4..7
  // are the most preferred, but any cover using them needs more sets.
  const SetCoverProblem problem =
      make_problem(4, {{0, 1}, {2, 3}, {0, 2}, {1, 3}, {0}, {1}, {2}, {3}},
                   {0.1, 0.1, 0.4, 0.4, 1.0, 1.0, 1.0, 1.0});
  const CoverResult result = choose_cover(problem);
  EXPECT_EQ(result.chosen, (std::vector<int>{2, 3}));
  EXPECT_EQ(result.status, CoverStatus::optimal);
  EXPECT_TRUE(result.solver_ran);
  EXPECT_DOUBLE_EQ(result.preference_sum, 0.8);
  CoverOptions count_only;
  count_only.tie_break = false;
  EXPECT_EQ(choose_cover(problem, count_only).chosen.size(), 2u);
}

TEST(CoverSolve, AlwaysCoversEverything) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const SetCoverProblem problem =
        random_problem(40 + 10 * static_cast<int>(seed % 5), 25, 0.05 + 0.01 * (seed % 7), seed);
    CoverOptions options;
    options.reduce = seed % 2 == 0;
    options.time_limit_seconds = 5.0;
    const CoverResult result = choose_cover(problem, options);
    ASSERT_TRUE(is_cover(problem, result.chosen)) << "seed " << seed;
    EXPECT_LE(static_cast<int>(result.chosen.size()), result.greedy_size);
    EXPECT_LE(result.lower_bound, static_cast<int>(result.chosen.size()));
  }
}

TEST(CoverSolve, TrivialInstances) {
  const CoverResult none = choose_cover(make_problem(0, {}));
  EXPECT_TRUE(none.chosen.empty());
  EXPECT_EQ(none.status, CoverStatus::optimal);
  EXPECT_FALSE(none.solver_ran);
  const CoverResult one = choose_cover(make_problem(3, {{0, 1}, {0, 1, 2}, {2}}));
  EXPECT_EQ(one.chosen, (std::vector<int>{1}));
  EXPECT_EQ(one.lower_bound, 1);
  EXPECT_FALSE(one.solver_ran);  // decided by the reductions
}

TEST(CoverSolve, GreedyMeetingTheBoundNeedsNoSearch) {
  // A ring of six elements and six sets of two neighbours: nothing reduces, the greedy cover
  // has three sets and elements 0, 2, 4 have no set in common.
  const std::vector<std::vector<int>> ring = {{0, 1}, {2, 3}, {4, 5}, {1, 2}, {3, 4}, {0, 5}};
  const CoverResult plain = choose_cover(make_problem(6, ring));
  EXPECT_EQ(plain.reduction.rows, 6);
  EXPECT_EQ(plain.chosen.size(), 3u);
  EXPECT_EQ(plain.status, CoverStatus::optimal);
  EXPECT_EQ(plain.lower_bound, 3);
  EXPECT_FALSE(plain.solver_ran);
  // With preferences CBC still chooses between the two covers of three sets.
  const CoverResult preferred = choose_cover(make_problem(6, ring, {0.9, 0.9, 0.1, 0.2, 0.2, 0.2}));
  EXPECT_EQ(preferred.chosen, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(preferred.status, CoverStatus::optimal);
  EXPECT_TRUE(preferred.solver_ran);
  EXPECT_FALSE(preferred.time_limited);
}

TEST(CoverSolve, UncoveredElementIsReported) {
  try {
    choose_cover(make_problem(5, {{0, 1}, {1, 4}}));
    FAIL() << "expected a SolverError";
  } catch (const SolverError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("element 2"), std::string::npos) << message;
    EXPECT_NE(message.find("1 more"), std::string::npos) << message;
  }
}

TEST(CoverSolve, TimeLimitIsRespectedOnAHardInstance) {
  // 300 elements, 150 overlapping random sets: far from provable within a second.
  const SetCoverProblem problem = random_problem(300, 150, 0.05, 7);
  for (const CbcDriver driver : {CbcDriver::standard, CbcDriver::branch_and_bound}) {
    CoverOptions options;
    options.time_limit_seconds = 1.0;
    options.driver = driver;
    const auto start = std::chrono::steady_clock::now();
    const CoverResult result = choose_cover(problem, options);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int driver_number = static_cast<int>(driver);
    EXPECT_LT(elapsed, 2.0) << driver_number;
    EXPECT_TRUE(is_cover(problem, result.chosen)) << driver_number;
    EXPECT_EQ(result.status, CoverStatus::feasible) << driver_number;
    EXPECT_TRUE(result.time_limited) << driver_number;
    EXPECT_GT(result.gap, 0.0) << driver_number;
    EXPECT_LT(result.lower_bound, static_cast<int>(result.chosen.size())) << driver_number;
    EXPECT_GT(result.lower_bound, 0) << driver_number;
    EXPECT_LE(static_cast<int>(result.chosen.size()), result.greedy_size) << driver_number;
  }
}

TEST(CoverSolve, SameInputSameOutput) {
  for (const bool reduce : {true, false}) {
    // CBC needs a real search here (a 170 x 162 program after the reductions).
    const SetCoverProblem problem = random_problem(300, 200, 0.02, 7);
    CoverOptions options;
    options.reduce = reduce;
    const CoverResult first = choose_cover(problem, options);
    const CoverResult second = choose_cover(problem, options);
    ASSERT_EQ(first.status, CoverStatus::optimal) << "the limit stopped it: not deterministic";
    ASSERT_TRUE(first.solver_ran);
    EXPECT_FALSE(first.time_limited);
    EXPECT_EQ(first.chosen, second.chosen);
    EXPECT_EQ(first.lower_bound, second.lower_bound);
    EXPECT_EQ(first.greedy_size, second.greedy_size);
    EXPECT_EQ(first.reduction.rows, second.reduction.rows);
    EXPECT_EQ(first.reduction.columns, second.reduction.columns);
  }
}

TEST(CoverSolve, StatusNames) {
  EXPECT_EQ(to_string(CoverStatus::optimal), "optimal");
  EXPECT_EQ(to_string(CoverStatus::optimal_count), "optimal count");
  EXPECT_EQ(to_string(CoverStatus::feasible), "feasible");
  EXPECT_EQ(to_string(CoverStatus::greedy_fallback), "greedy fallback");
}

// ---------------------------------------------------------------------------------------------
// Adapter for the candidate boxes.

Candidates four_face_candidates() {
  // Four faces in the plane z = 0; face 0 has four times the area of each of the others.
  Candidates c;
  c.mesh.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(3, 0, 0),
                     Vec3(4, 0, 0), Vec3(3, 1, 0), Vec3(5, 0, 0), Vec3(6, 0, 0),
                     Vec3(5, 1, 0), Vec3(7, 0, 0), Vec3(8, 0, 0), Vec3(7, 1, 0)};
  c.mesh.faces = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}};
  c.covered_faces = {{0, 1, 2}, {2, 3}, {0, 1}, {1, 2, 3}};
  c.boxes.resize(4);
  return c;
}

TEST(CoverCandidates, PreferenceIsTheCoveredAreaFraction) {
  const SetCoverProblem problem = covering_problem(four_face_candidates());
  EXPECT_EQ(problem.element_count, 4);
  ASSERT_EQ(problem.preference.size(), 4u);
  EXPECT_NEAR(problem.preference[0], 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(problem.preference[1], 2.0 / 7.0, 1e-12);
  EXPECT_NEAR(problem.preference[2], 5.0 / 7.0, 1e-12);
  EXPECT_NEAR(problem.preference[3], 3.0 / 7.0, 1e-12);
}

TEST(CoverCandidates, ChoosesTheFewestBoxesWithTheMostArea) {
  // Covers with two boxes: {0,1}, {0,3}, {1,2}, {2,3}; {0,3} covers the most area (9/7).
  const CoverResult result = cover_candidates(four_face_candidates());
  EXPECT_EQ(result.chosen, (std::vector<int>{0, 3}));
  EXPECT_EQ(result.status, CoverStatus::optimal);
}

TEST(CoverCandidates, UncoveredFaceIsReported) {
  Candidates c = four_face_candidates();
  c.covered_faces = {{0, 1}, {1}, {0}, {1}};
  try {
    cover_candidates(c);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("face 2 (of 4)"), std::string::npos) << message;
    EXPECT_NE(message.find("1 more faces"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace hfb
