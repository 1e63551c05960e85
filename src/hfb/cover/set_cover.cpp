#include "hfb/cover/set_cover.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "hfb/core/error.hpp"
#include "hfb/cover/cbc_solve.hpp"
#include "hfb/cover/greedy.hpp"
#include "hfb/cover/local_search.hpp"
#include "hfb/cover/reduce.hpp"

namespace hfb {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void check_problem(const SetCoverProblem& problem, const CoverOptions& options) {
  assert(problem.element_count >= 0);
  assert(problem.preference.empty() || problem.preference.size() == problem.sets.size());
  assert(options.time_limit_seconds > 0.0);
  assert(options.tie_break_seconds > 0.0);
  assert(options.preference_steps >= 1 && options.preference_steps <= 1000000);
  assert(options.local_search_work >= 0);
  for (const std::vector<int>& set : problem.sets) {
    assert(std::adjacent_find(set.begin(), set.end(), [](int a, int b) { return a >= b; }) ==
           set.end());
    assert(set.empty() || (set.front() >= 0 && set.back() < problem.element_count));
  }
  for (double p : problem.preference) assert(p >= 0.0 && p <= 1.0);
  (void)problem;
  (void)options;
}

// element -> the sets covering it; throws when one lies in no set.
std::vector<std::vector<int>> element_sets_of(const SetCoverProblem& problem) {
  std::vector<std::vector<int>> element_sets = transpose(problem.sets, problem.element_count);
  const auto uncovered = std::find_if(element_sets.begin(), element_sets.end(),
                                      [](const std::vector<int>& sets) { return sets.empty(); });
  if (uncovered != element_sets.end()) {
    const auto count = std::count_if(element_sets.begin(), element_sets.end(),
                                     [](const std::vector<int>& sets) { return sets.empty(); });
    std::ostringstream message;
    message << "minimal covering: element " << (uncovered - element_sets.begin()) << " (of "
            << problem.element_count << ") lies in none of the " << problem.sets.size()
            << " sets, and " << count - 1
            << " more elements are uncovered; the stage that built the sets must cover every "
               "element (this is a bug there, please report it)";
    throw SolverError(message.str());
  }
  return element_sets;
}

// Preferences rounded to integers 0..steps (all 0 without tie-break).
std::vector<int> quantised_preferences(const SetCoverProblem& problem,
                                       const CoverOptions& options) {
  std::vector<int> quality(problem.sets.size(), 0);
  if (!options.tie_break) return quality;
  for (std::size_t s = 0; s < problem.preference.size(); ++s) {
    quality[s] = static_cast<int>(std::lround(problem.preference[s] * options.preference_steps));
  }
  return quality;
}

std::vector<int> original_sets(const std::vector<int>& columns, const ReducedProblem& reduced) {
  std::vector<int> sets = reduced.forced;
  for (int c : columns) sets.push_back(reduced.columns[c]);
  std::sort(sets.begin(), sets.end());
  return sets;
}

// Lower bound on the number of columns from a bound on the objective: a cover of k columns
// costs at most k. The tolerance absorbs CBC's rounding.
int count_bound(double objective_bound, int row_count) {
  const int from_bound =
      std::isfinite(objective_bound) ? static_cast<int>(std::ceil(objective_bound - 1e-6)) : 0;
  return std::max(from_bound, row_count > 0 ? 1 : 0);
}

void finish(CoverResult& result, const SetCoverProblem& problem) {
  const int count = static_cast<int>(result.chosen.size());
  result.lower_bound = std::min(result.lower_bound, count);
  result.gap = count > 0 ? static_cast<double>(count - result.lower_bound) / count : 0.0;
  result.preference_sum = 0.0;
  if (!problem.preference.empty()) {
    for (int s : result.chosen) result.preference_sum += problem.preference[s];
  }
}

struct Budget {
  Clock::time_point start;
  double seconds;
  [[nodiscard]] double left() const { return seconds - seconds_since(start); }
};

CbcSettings cbc_settings(const CoverOptions& options, double seconds) {
  CbcSettings settings;
  settings.seconds = std::max(seconds, 0.01);
  settings.log_level = options.solver_log_level;
  settings.random_seed = options.random_seed;
  settings.driver = options.driver;
  return settings;
}

bool usable(const CbcOutcome& outcome, const CoveringProgram& program) {
  return outcome.has_solution &&
         covers_all(outcome.chosen, program.column_rows, program.row_count) &&
         (program.max_columns < 0 ||
          static_cast<int>(outcome.chosen.size()) <= program.max_columns);
}

struct CountPhase {
  std::vector<int> cover;  ///< columns
  int lower_bound = 0;     ///< on the number of columns
  bool proven = false;     ///< cover has the fewest columns
  bool solver_ran = false;
  bool time_limited = false;
  std::string failure;  ///< why CBC's answer was unusable (then cover is the start)
};

// Phase 1: the fewest columns, with unit costs (CBC prunes on the integral count). CBC is not
// needed when the start already meets the disjoint-rows bound.
CountPhase fewest_columns(const CoveringProgram& program, int packing_bound,
                          const CoverOptions& options, const Budget& budget) {
  CountPhase phase;
  phase.cover = program.start;
  phase.lower_bound = packing_bound;
  if (packing_bound >= static_cast<int>(program.start.size())) {
    phase.proven = true;
    return phase;
  }
  const CbcOutcome outcome = solve_with_cbc(program, cbc_settings(options, budget.left()));
  phase.solver_ran = true;
  phase.time_limited = outcome.stopped_by_time;
  if (outcome.timed_out) return phase;  // the start and the bound, unproven
  if (!usable(outcome, program)) {
    phase.failure = outcome.has_solution ? "CBC returned a selection that does not cover every row"
                                         : outcome.message;
    return phase;
  }
  phase.cover = outcome.chosen;
  phase.lower_bound = std::max(packing_bound, count_bound(outcome.best_bound, program.row_count));
  phase.proven =
      outcome.proven_optimal || phase.lower_bound >= static_cast<int>(phase.cover.size());
  return phase;
}

struct TieBreak {
  bool solver_ran = false;
  bool proven = false;
  bool time_limited = false;
};

// Phase 2: among the covers with as many columns as `best`, the largest quality sum:
// min sum (steps - quality) x with sum x <= |best|, from best.
TieBreak break_ties(std::vector<int>& best, CoveringProgram program,
                    const std::vector<int>& column_quality, const CoverOptions& options,
                    const Budget& budget) {
  const double seconds = std::min(budget.left(), options.tie_break_seconds);
  if (seconds <= 0.0) return {.time_limited = true};
  program.cost.clear();
  for (int q : column_quality) program.cost.push_back(options.preference_steps - q);
  program.max_columns = static_cast<int>(best.size());
  program.start = best;
  CbcSettings settings = cbc_settings(options, seconds);
  // Cuts barely move the bound of the weighted program but take most of the time (docs/cover.md).
  settings.cuts = false;
  const CbcOutcome outcome = solve_with_cbc(program, settings);
  if (!usable(outcome, program)) return {true, false, outcome.stopped_by_time};
  best = outcome.chosen;
  return {true, outcome.proven_optimal, outcome.stopped_by_time};
}

// Greedy start, phase 1 (fewest sets), swaps and phase 2 (the tie-break among them). Fills
// chosen, status, the bound and the timings.
void solve_reduced(const SetCoverProblem& problem, const CoverOptions& options,
                   const ReducedProblem& reduced, const std::vector<int>& quality,
                   const Budget& budget, CoverResult& result) {
  const auto greedy_start = Clock::now();
  CoveringProgram program;
  program.row_count = static_cast<int>(reduced.rows.size());
  const int column_count = static_cast<int>(reduced.columns.size());
  program.column_rows = transpose(reduced.rows, column_count);
  std::vector<int> column_quality;
  for (int s : reduced.columns) column_quality.push_back(quality[s]);
  program.start = greedy_cover(program.column_rows, program.row_count, column_quality);
  program.cost.assign(column_count, 1.0);
  const int packing_bound = disjoint_rows_bound(reduced.rows, column_count);
  const int forced = static_cast<int>(reduced.forced.size());
  result.greedy_size = forced + static_cast<int>(program.start.size());
  // Small programs need few steps: the search visits at most a thousand entries per entry.
  const std::int64_t work =
      std::min<std::int64_t>(options.local_search_work, 1000 * reduced.stats.reduced_nonzeros);
  program.start =
      shrink_cover(program.start, program.column_rows, reduced.rows,
                   {work, static_cast<std::uint32_t>(options.random_seed), packing_bound});
  result.start_size = forced + static_cast<int>(program.start.size());
  result.greedy_seconds = seconds_since(greedy_start);

  const auto solver_start = Clock::now();
  const CountPhase phase = fewest_columns(program, packing_bound, options, budget);
  result.solver_ran = phase.solver_ran;
  result.time_limited = phase.time_limited;
  result.lower_bound = forced + phase.lower_bound;
  std::vector<int> best = phase.cover;
  const bool ties_matter = std::any_of(column_quality.begin(), column_quality.end(),
                                       [&](int q) { return q != column_quality.front(); });
  // Cheap first: swaps improve the tie-break of any cover, phase 2 may then prove the best.
  if (ties_matter) improve_by_swaps(best, program.column_rows, reduced.rows, column_quality);
  if (!phase.failure.empty()) {
    result.status = CoverStatus::greedy_fallback;
    result.solver_message = phase.failure;
  } else if (!phase.proven) {
    result.status = CoverStatus::feasible;
  } else if (!ties_matter) {
    result.status = CoverStatus::optimal;
  } else {
    const auto tie_break_start = Clock::now();
    const TieBreak tie_break = break_ties(best, program, column_quality, options, budget);
    result.solver_ran = result.solver_ran || tie_break.solver_ran;
    result.time_limited = result.time_limited || tie_break.time_limited;
    result.status = tie_break.proven ? CoverStatus::optimal : CoverStatus::optimal_count;
    result.tie_break_seconds = seconds_since(tie_break_start);
  }
  result.solver_seconds = seconds_since(solver_start);
  result.chosen = original_sets(best, reduced);
  // Only a search cut short by the time limit can leave a set to spare.
  remove_redundant(result.chosen, problem.sets, problem.element_count, quality);
}

}  // namespace

std::string to_string(CoverStatus status) {
  switch (status) {
    case CoverStatus::optimal:
      return "optimal";
    case CoverStatus::optimal_count:
      return "optimal count";
    case CoverStatus::feasible:
      return "feasible";
    case CoverStatus::greedy_fallback:
      return "greedy fallback";
  }
  return "unknown";
}

CoverResult choose_cover(const SetCoverProblem& problem, const CoverOptions& options) {
  const auto start = Clock::now();
  check_problem(problem, options);
  const std::vector<int> quality = quantised_preferences(problem, options);
  const ReducedProblem reduced = reduce_cover(
      element_sets_of(problem), static_cast<int>(problem.sets.size()), quality, options.reduce);
  CoverResult result;
  result.reduction = reduced.stats;
  if (reduced.rows.empty()) {
    result.chosen = reduced.forced;
    result.greedy_size = static_cast<int>(result.chosen.size());
    result.start_size = result.greedy_size;
    result.lower_bound = result.greedy_size;
    result.status = CoverStatus::optimal;
  } else {
    solve_reduced(problem, options, reduced, quality, Budget{start, options.time_limit_seconds},
                  result);
  }
  assert(covers_all(result.chosen, problem.sets, problem.element_count));
  result.total_seconds = seconds_since(start);
  finish(result, problem);
  return result;
}

}  // namespace hfb
