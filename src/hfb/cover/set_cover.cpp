#include "hfb/cover/set_cover.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <sstream>

#include "hfb/core/error.hpp"
#include "hfb/cover/cbc_solve.hpp"
#include "hfb/cover/greedy.hpp"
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
  assert(options.preference_steps >= 1 && options.preference_steps <= 1000000);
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

// Costs 1 - quality / (2 (U + 1) steps), U = the size of a known cover: any cover of at most
// U + 1 columns then loses at most 1/2 to the tie-break, so a cover with fewer columns always
// costs less, and every cover of more than U + 1 columns costs more than the known one. Within
// a count, the larger quality sum wins. Objectives are multiples of 1 / (2 (U + 1) steps).
CoveringProgram covering_program(const ReducedProblem& reduced,
                                 std::vector<std::vector<int>> column_rows,
                                 const std::vector<int>& quality, std::vector<int> start,
                                 int steps) {
  CoveringProgram program;
  program.row_count = static_cast<int>(reduced.rows.size());
  program.column_rows = std::move(column_rows);
  const bool any_quality = std::any_of(reduced.columns.begin(), reduced.columns.end(),
                                       [&](int s) { return quality[s] > 0; });
  const double denominator = 2.0 * (static_cast<double>(start.size()) + 1.0) * steps;
  program.objective_step = any_quality ? 1.0 / denominator : 1.0;
  for (int s : reduced.columns) program.cost.push_back(1.0 - quality[s] / denominator);
  program.start = std::move(start);
  return program;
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

// Greedy start, CBC, and what its outcome means; fills chosen, status and the bound.
void solve_reduced(const SetCoverProblem& problem, const CoverOptions& options,
                   const ReducedProblem& reduced, const std::vector<int>& quality,
                   Clock::time_point start, CoverResult& result) {
  const auto greedy_start = Clock::now();
  const int row_count = static_cast<int>(reduced.rows.size());
  std::vector<std::vector<int>> column_rows =
      transpose(reduced.rows, static_cast<int>(reduced.columns.size()));
  std::vector<int> column_quality;
  for (int s : reduced.columns) column_quality.push_back(quality[s]);
  std::vector<int> greedy = greedy_cover(column_rows, row_count, column_quality);
  result.greedy_seconds = seconds_since(greedy_start);
  result.greedy_size = static_cast<int>(reduced.forced.size() + greedy.size());
  const std::vector<int> greedy_sets = original_sets(greedy, reduced);

  const auto solver_start = Clock::now();
  CbcSettings settings;
  settings.seconds = std::max(options.time_limit_seconds - seconds_since(start), 0.01);
  settings.log_level = options.solver_log_level;
  settings.random_seed = options.random_seed;
  settings.driver = options.driver;
  const CoveringProgram program = covering_program(reduced, std::move(column_rows), quality,
                                                   std::move(greedy), options.preference_steps);
  const CbcOutcome outcome = solve_with_cbc(program, settings);
  result.solver_ran = true;
  result.solver_seconds = seconds_since(solver_start);

  const int forced = static_cast<int>(reduced.forced.size());
  if (!outcome.has_solution || !covers_all(outcome.chosen, program.column_rows, row_count)) {
    result.chosen = greedy_sets;
    result.lower_bound = forced + 1;
    result.status = CoverStatus::greedy_fallback;
    result.solver_message = outcome.has_solution
                                ? "CBC returned a selection that does not cover every row"
                                : outcome.message;
    return;
  }
  result.chosen = original_sets(outcome.chosen, reduced);
  // Only a search cut short by the time limit can leave a set to spare.
  remove_redundant(result.chosen, problem.sets, problem.element_count, quality);
  result.lower_bound = forced + count_bound(outcome.best_bound, row_count);
  const int count = static_cast<int>(result.chosen.size());
  result.status = outcome.proven_optimal        ? CoverStatus::optimal
                  : result.lower_bound >= count ? CoverStatus::optimal_count
                                                : CoverStatus::feasible;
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
    result.lower_bound = result.greedy_size;
    result.status = CoverStatus::optimal;
  } else {
    solve_reduced(problem, options, reduced, quality, start, result);
  }
  assert(covers_all(result.chosen, problem.sets, problem.element_count));
  result.total_seconds = seconds_since(start);
  finish(result, problem);
  return result;
}

}  // namespace hfb
