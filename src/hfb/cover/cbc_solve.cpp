#include "hfb/cover/cbc_solve.hpp"

#include <cstdio>
#include <exception>
#include <mutex>
#include <utility>

#include <coin/CbcModel.hpp>
#include <coin/CbcSolver.hpp>
#include <coin/ClpSimplex.hpp>
#include <coin/CoinError.hpp>
#include <coin/OsiClpSolverInterface.hpp>

namespace hfb {
namespace {

std::mutex cbc_mutex;  // CbcMain1 is not reentrant

OsiClpSolverInterface build_solver(const CoveringProgram& program, int log_level) {
  const int column_count = static_cast<int>(program.column_rows.size());
  const bool limited = program.max_columns >= 0;
  const int row_count = program.row_count + (limited ? 1 : 0);
  std::vector<CoinBigIndex> starts = {0};  // compressed columns
  std::vector<int> rows;
  for (const std::vector<int>& column : program.column_rows) {
    rows.insert(rows.end(), column.begin(), column.end());
    if (limited) rows.push_back(program.row_count);  // the cardinality row comes last
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
  }
  const std::vector<double> ones(rows.size(), 1.0);
  const std::vector<double> column_lower(column_count, 0.0), column_upper(column_count, 1.0);
  std::vector<double> row_lower(row_count, 1.0), row_upper(row_count, COIN_DBL_MAX);
  if (limited) {
    row_lower.back() = -COIN_DBL_MAX;
    row_upper.back() = program.max_columns;
  }
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(log_level);
  solver.loadProblem(column_count, row_count, starts.data(), rows.data(), ones.data(),
                     column_lower.data(), column_upper.data(), program.cost.data(),
                     row_lower.data(), row_upper.data());
  for (int c = 0; c < column_count; ++c) solver.setInteger(c);
  return solver;
}

std::vector<double> indicator(const std::vector<int>& chosen, int column_count) {
  std::vector<double> x(column_count, 0.0);
  for (int c : chosen) x[c] = 1.0;
  return x;
}

CbcOutcome read_outcome(CbcModel& model, int column_count) {
  CbcOutcome outcome;
  outcome.best_bound = model.getBestPossibleObjValue();
  outcome.proven_optimal = model.isProvenOptimal();
  outcome.stopped_by_time = model.isSecondsLimitReached();
  const double* x = model.bestSolution();
  if (x == nullptr || model.getNumCols() != column_count) {
    // The program is feasible (the start covers it); CBC says otherwise when the time limit
    // cuts its preprocessing short.
    outcome.message = model.isProvenInfeasible()
                          ? "CBC declared the covering program infeasible, which it is not "
                            "(seen when the time limit stops its preprocessing)"
                          : "CBC returned no solution";
    return outcome;
  }
  for (int c = 0; c < column_count; ++c) {
    if (x[c] > 0.5) outcome.chosen.push_back(c);
  }
  outcome.has_solution = true;
  return outcome;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// CBC's standard driver, as the cbc program runs it, with the start given as a MIP start.
CbcOutcome run_standard(const OsiClpSolverInterface& solver, const CoveringProgram& program,
                        const CbcSettings& settings) {
  const int column_count = static_cast<int>(program.column_rows.size());
  CbcModel model(solver);
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  data.noPrinting_ = settings.log_level == 0;
  data.useSignalHandler_ = false;
  std::vector<std::pair<std::string, double>> start;
  start.reserve(column_count);
  const std::vector<double> x = indicator(program.start, column_count);
  for (int c = 0; c < column_count; ++c) start.emplace_back(model.solver()->getColName(c), x[c]);
  model.setMIPStart(start);
  // Elapsed rather than CPU time: the limit is the user's wait. One thread (deterministic).
  std::vector<std::pair<std::string, std::string>> parameters = {
      {"-log", std::to_string(settings.log_level)},
      {"-timeMode", "elapsed"},
      {"-seconds", number(settings.seconds)},
      {"-threads", "0"},
      {"-randomSeed", std::to_string(settings.random_seed)},
      {"-randomCbcSeed", std::to_string(settings.random_seed)},
      {"-increment", "0.5"}};  // objectives are integers: look only for better ones
  if (!settings.cuts) parameters.emplace_back("-cuts", "off");
  std::vector<const char*> argv = {"hfblocks"};
  for (const auto& [name, value] : parameters) {
    argv.push_back(name.c_str());
    argv.push_back(value.c_str());
  }
  argv.push_back("-solve");
  argv.push_back("-quit");
  CbcMain1(
      static_cast<int>(argv.size()), argv.data(), model, [](CbcModel*, int) { return 0; }, data);
  return read_outcome(model, column_count);
}

// CbcModel::branchAndBound on the program as given, from the start as incumbent.
CbcOutcome run_branch_and_bound(const OsiClpSolverInterface& solver, const CoveringProgram& program,
                                const CbcSettings& settings) {
  const int column_count = static_cast<int>(program.column_rows.size());
  CbcModel model(solver);
  model.setLogLevel(settings.log_level);
  model.setUseElapsedTime(true);
  model.setMaximumSeconds(settings.seconds);
  model.setRandomSeed(settings.random_seed);
  model.setNumberThreads(0);
  model.setDblParam(CbcModel::CbcCutoffIncrement, 0.5);  // integral objectives
  const std::vector<double> x = indicator(program.start, column_count);
  double start_objective = 0.0;
  for (int c : program.start) start_objective += program.cost[c];
  model.setBestSolution(x.data(), column_count, start_objective, true);
  model.initialSolve();  // from the solved relaxation's basis: no iterations
  model.branchAndBound();
  return read_outcome(model, column_count);
}

// CBC does not watch its time limit while it solves the root LP, which takes minutes on
// programs of millions of entries: solve it here under the limit first (CBC then starts from
// the optimal basis). False when the limit stopped it.
bool solve_relaxation(OsiClpSolverInterface& solver, double seconds) {
  ClpSimplex& clp = *solver.getModelPtr();
  double no_limit = -1.0;
  clp.getDblParam(ClpMaxWallSeconds, no_limit);
  clp.setMaximumWallSeconds(seconds);
  solver.initialSolve();
  clp.setMaximumWallSeconds(no_limit);
  return solver.isProvenOptimal();
}

}  // namespace

CbcOutcome solve_with_cbc(const CoveringProgram& program, const CbcSettings& settings) {
  const std::lock_guard<std::mutex> lock(cbc_mutex);
  try {
    OsiClpSolverInterface solver = build_solver(program, settings.log_level);
    if (!solve_relaxation(solver, settings.seconds)) {
      CbcOutcome outcome;
      outcome.timed_out = true;
      outcome.stopped_by_time = true;
      outcome.message = "the time limit ran out while solving the LP relaxation";
      return outcome;
    }
    return settings.driver == CbcDriver::standard ? run_standard(solver, program, settings)
                                                  : run_branch_and_bound(solver, program, settings);
  } catch (const CoinError& error) {
    CbcOutcome outcome;
    outcome.message =
        "CBC failed in " + error.className() + "::" + error.methodName() + ": " + error.message();
    return outcome;
  } catch (const std::exception& error) {
    CbcOutcome outcome;
    outcome.message = std::string("CBC failed: ") + error.what();
    return outcome;
  }
}

}  // namespace hfb
