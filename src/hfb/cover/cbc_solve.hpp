// The 0/1 covering program handed to COIN-OR CBC (headers stay in the .cpp).
#pragma once

#include <string>
#include <vector>

#include "hfb/cover/set_cover.hpp"

namespace hfb {

struct CoveringProgram {
  /// min sum cost[c] x[c]  s.t.  for every row r: sum of x[c] over columns c covering r >= 1,
  /// and sum of all x[c] <= max_columns when max_columns >= 0.
  std::vector<std::vector<int>> column_rows;  ///< per column, its rows, increasing
  int row_count = 0;
  std::vector<double> cost;  ///< per column, integral and >= 0
  int max_columns = -1;
  std::vector<int> start;  ///< a feasible cover (column indices), the first incumbent
};

struct CbcSettings {
  double seconds = 30.0;  ///< wall-clock limit, > 0
  bool cuts = true;       ///< the standard driver's cut generators (off: branching alone)
  int log_level = 0;
  int random_seed = 1;
  CbcDriver driver = CbcDriver::standard;
};

struct CbcOutcome {
  bool has_solution = false;
  std::vector<int> chosen;  ///< column indices, increasing (when has_solution)
  double best_bound = 0.0;  ///< proven lower bound on the objective
  bool proven_optimal = false;
  bool timed_out = false;        ///< the LP relaxation alone took the whole limit: no answer
  bool stopped_by_time = false;  ///< the time limit ended the solve (timed_out included)
  std::string message;           ///< what went wrong, when there is no solution
};

/// Solves the program with CBC. Never throws for solver trouble: reports it in the outcome.
/// Calls are serialised (CBC's driver keeps some global state).
CbcOutcome solve_with_cbc(const CoveringProgram& program, const CbcSettings& settings);

}  // namespace hfb
