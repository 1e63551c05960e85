// The project's error policy: a few exception types, each mapped to a distinct exit code by
// the CLI. Messages say what is wrong, where, and what to do. Programmer errors use assert.
#pragma once

#include <stdexcept>
#include <string>

namespace hfb {

/// Exit codes of the hfblocks command (documented in docs/cli.md).
enum class ExitCode : int {
  ok = 0,
  internal_error = 1,  ///< a bug or an unexpected failure
  usage = 2,           ///< bad command line
  unusable_input = 3,  ///< the input mesh cannot be used (unreadable, open, self-intersecting...)
  invalid_result = 4,  ///< the validator rejected a decomposition
  io_error = 5,        ///< an output could not be written
  solver_error = 6,    ///< an optimisation back end failed
};

/// Base of all hfblocks errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  [[nodiscard]] virtual ExitCode exit_code() const { return ExitCode::internal_error; }
};

/// The input mesh or input file cannot be used as given.
class InputError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const override { return ExitCode::unusable_input; }
};

/// Options or arguments that make no sense together.
class UsageError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const override { return ExitCode::usage; }
};

/// A decomposition failed validation.
class InvalidResultError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const override { return ExitCode::invalid_result; }
};

/// Reading or writing a file failed for reasons other than its content.
class IoError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const override { return ExitCode::io_error; }
};

/// A numerical or combinatorial solver failed.
class SolverError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const override { return ExitCode::solver_error; }
};

}  // namespace hfb
