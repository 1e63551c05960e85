// Helpers shared by the tests: where things are, and running the CLI.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hfb::test {

/// ../shared/models next to the repository root (or $HFB_MODELS_DIR); nullopt when absent.
/// Tests that need it call GTEST_SKIP() when it is missing.
std::optional<std::filesystem::path> shared_models_dir();

/// A fresh, empty folder under the build tree for one test; removed at the next run.
std::filesystem::path scratch_dir(const std::string& name);

struct CliResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs the hfblocks binary with `args` (no shell involved) and waits for it.
CliResult run_cli(const std::vector<std::string>& args);

/// Runs `argv[0]` (searched in PATH when it has no slash) with the rest as its arguments;
/// exit code 127 when it cannot be started.
CliResult run_program(const std::vector<std::string>& argv);

/// True when `name` is an executable file in one of PATH's folders.
bool in_path(const std::string& name);

/// Writes `content` to `path` as is.
void write_file(const std::filesystem::path& path, const std::string& content);
std::string read_file(const std::filesystem::path& path);

}  // namespace hfb::test
