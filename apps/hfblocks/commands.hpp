// The hfblocks subcommands. Each apps/hfblocks/cmd_*.cpp registers one subcommand; its
// callback turns options into one library call, prints the result and sets the exit status.
// Errors are thrown as hfb::Error and mapped to exit codes in main.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "hfb/core/units.hpp"
#include "hfb/mesh/load.hpp"

namespace hfb::cli {

/// Adds one subcommand to `root`; its callback writes the exit status into `exit_status`.
using AddCommand = void (*)(CLI::App& root, int& exit_status);

/// Registers a subcommand; `rank` orders them in --help. Call from a namespace-scope
/// initializer: `const bool registered = register_command(10, add_info_command);`
bool register_command(int rank, AddCommand add);
/// Adds every registered subcommand, in rank order.
void add_registered_commands(CLI::App& root, int& exit_status);

/// Adds `--unit mm|cm|m|in` (default mm) to a subcommand.
void add_unit_option(CLI::App& command, Unit& unit);
/// Adds `--fill-holes` and `--repair-scan` (LoadOptions::fill_holes, repair_scan) to a subcommand
/// that reads a model.
void add_repair_flags(CLI::App& command, LoadOptions& load);

}  // namespace hfb::cli
