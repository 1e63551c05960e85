// Stage 4 of the pipeline (paper 4.2.2): the minimal covering. Chooses the fewest sets whose
// union is every element, as the paper's 0/1 program, solved exactly with COIN-OR CBC after
// exact reductions and from a greedy start. Independent of what the sets are: the adapter for
// candidate boxes is in cover.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hfb {

/// A set-cover instance: elements 0..element_count-1 and sets of them.
struct SetCoverProblem {
  int element_count = 0;
  /// Per set, its elements: strictly increasing, each in [0, element_count).
  std::vector<std::vector<int>> sets;
  /// Tie-breaking key per set, in [0, 1] (larger preferred), or empty (all equal). Among the
  /// covers with the fewest sets the one with the largest sum of preferences wins; keys are
  /// resolved to steps of 1 / CoverOptions::preference_steps.
  std::vector<double> preference;
};

/// Which CBC entry point solves the reduced program.
enum class CbcDriver {
  standard,          ///< CbcMain0/CbcMain1: CBC's own preprocessing, cut generators, heuristics
  branch_and_bound,  ///< CbcModel::branchAndBound alone (no cuts, no heuristics; for comparison)
};

struct CoverOptions {
  /// Wall-clock budget of the whole call, seconds (> 0; default 10). The reductions, the
  /// greedy start and the local search run first; CBC gets what is left and stops at the limit
  /// with its best cover and the best bound so far (then the answer may depend on machine load:
  /// CoverResult::time_limited).
  double time_limit_seconds = 10.0;
  /// CBC's log level on standard output (0 = silent, default; 1 = progress; up to 3 = details).
  int solver_log_level = 0;
  /// Seed of CBC's and CLP's pseudo-random choices (1..2147483647; default 1). The same input,
  /// options and seed give the same cover unless the time limit stops the search.
  int random_seed = 1;
  /// Apply the exact reductions before CBC (default true). false only to measure their effect.
  bool reduce = true;
  /// Prefer, among covers with the fewest sets, the largest sum of SetCoverProblem::preference
  /// (default true). false: any cover with the fewest sets.
  bool tie_break = true;
  /// Wall-clock budget of the tie-break search, seconds (> 0; default 10), within
  /// time_limit_seconds. It starts once the fewest sets are proven; when it runs out the
  /// result is the best tie-break found (CoverStatus::optimal_count).
  double tie_break_seconds = 10.0;
  /// Resolution of the preferences: each is rounded to a multiple of 1 / preference_steps
  /// (1..1000000; default 1000): preferences closer than that may count as equal.
  int preference_steps = 1000;
  /// See CbcDriver (default standard: measured fastest, see docs/cover.md).
  CbcDriver driver = CbcDriver::standard;
  /// Work of the local search that shrinks the greedy cover before CBC starts from it, in
  /// row-column entries visited (>= 0; default 5e6, about 0.015 s; 0 = none), and at most 1000
  /// per entry of the reduced program. Counted, not timed: the cover does not depend on the
  /// machine's load (LocalSearchOptions::work).
  std::int64_t local_search_work = 5'000'000;
};

/// What the exact reductions did (counts of rows = distinct constraints, columns = sets).
struct ReductionStats {
  int elements = 0;                ///< rows before
  int sets = 0;                    ///< columns before
  long long nonzeros = 0;          ///< sum of set sizes before
  int rows = 0;                    ///< rows left for the solver
  int columns = 0;                 ///< columns left for the solver
  long long reduced_nonzeros = 0;  ///< entries left for the solver
  int identical_rows = 0;          ///< rows merged into an identical row
  int dominated_rows = 0;          ///< rows implied by a row with fewer sets
  int dominated_columns = 0;       ///< columns dropped for a column at least as good
  int empty_columns = 0;           ///< columns left covering no row
  int forced_columns = 0;          ///< columns fixed in every cover (a row had only them)
  int rows_covered_by_forced = 0;  ///< rows removed because a forced column covers them
  int rounds = 0;                  ///< passes until nothing changed
  double seconds = 0.0;            ///< wall-clock time of the reductions
};

enum class CoverStatus {
  optimal,          ///< proven fewest sets and, with tie_break, the best tie-break among them
  optimal_count,    ///< proven fewest sets; the time limit stopped (or left no time for) the
                    ///< tie-break search: the best tie-break found so far
  feasible,         ///< stopped by the time limit: a cover, with a gap to the lower bound
  greedy_fallback,  ///< CBC failed or found nothing: the greedy cover (see solver_message)
};

/// "optimal", "optimal count", "feasible" or "greedy fallback".
std::string to_string(CoverStatus status);

struct CoverResult {
  std::vector<int> chosen;  ///< indices of the chosen sets, increasing; they cover everything
  CoverStatus status = CoverStatus::optimal;
  int lower_bound = 0;          ///< proven lower bound on the number of sets of any cover
  double gap = 0.0;             ///< (chosen.size() - lower_bound) / chosen.size(), 0 if optimal
  double preference_sum = 0.0;  ///< sum of the chosen sets' preferences (0 without them)
  int greedy_size = 0;          ///< size of the greedy cover
  int start_size = 0;           ///< size of the cover CBC started from (the local search's)
  bool solver_ran = false;      ///< false when the reductions or the disjoint-rows bound decided
  bool time_limited = false;    ///< the time limit cut a search short: the cover may depend on
                                ///< the machine's load (else it is the same on every run)
  std::string solver_message;   ///< why the greedy cover was used, for greedy_fallback
  ReductionStats reduction;
  double greedy_seconds = 0.0;     ///< wall-clock time of the greedy start and local search
  double solver_seconds = 0.0;     ///< wall-clock time of CBC, both phases
  double tie_break_seconds = 0.0;  ///< of which the tie-break phase
  double total_seconds = 0.0;      ///< wall-clock time of the whole call
};

/// Solves the instance: reductions, greedy start, CBC for the fewest sets, then CBC for the
/// best tie-break among covers of that size, final redundancy check. Throws
/// SolverError when some element lies in no set (naming it). The sets' element lists must be
/// strictly increasing and in range (asserted).
CoverResult choose_cover(const SetCoverProblem& problem, const CoverOptions& options = {});

}  // namespace hfb
