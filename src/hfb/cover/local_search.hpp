// A smaller cover than the greedy one, by local search with row weights (after Gao, Weise and
// Li 2015, "An efficient local search heuristic with row weighting for the unicost set
// covering problem"): CBC's standard driver often does not improve on the greedy start within
// its share of the time on the harder coverings (height-limited statues: 55 boxes after 2 s
// where 51 are optimal), and a better start costs it nothing.
#pragma once

#include <cstdint>
#include <vector>

namespace hfb {

struct LocalSearchOptions {
  /// Work budget, in row-column entries visited (>= 0; default 5e6, about 0.015 s): counted,
  /// not timed, so that the result does not depend on the machine or its load.
  std::int64_t work = 5'000'000;
  /// Seed of the uncovered row picked at each step (>= 0; default 1).
  std::uint32_t random_seed = 1;
  /// Stop once a cover this small is found (a proven lower bound; default 0: never early).
  int lower_bound = 0;
};

/// The smallest cover of rows 0..row_count-1 found from `start` (a cover, column indices),
/// no larger than it; increasing column indices. column_rows[c] lists the rows of column c and
/// row_columns is its transpose. Each step drops the chosen column whose rows are best covered
/// by others, then adds, for a random uncovered row, the column covering the most weight of
/// uncovered rows (not the column just dropped); uncovered rows gain weight after each step, so
/// that rows hard to cover attract columns. Whenever the columns cover every row, the cover is
/// kept and the chosen column that costs least is dropped.
std::vector<int> shrink_cover(const std::vector<int>& start,
                              const std::vector<std::vector<int>>& column_rows,
                              const std::vector<std::vector<int>>& row_columns,
                              const LocalSearchOptions& options = {});

}  // namespace hfb
