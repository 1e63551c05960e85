// hfblocks: decompose a closed triangle mesh into axis-aligned height-field blocks.
#include <cstdio>
#include <exception>
#include <iostream>

#include "hfb/core/error.hpp"

#include "commands.hpp"

namespace {

// Parse, run the command, map its errors to exit codes.
int run(int argc, char** argv) {
  CLI::App app{
      "hfblocks: decompose a closed triangle mesh into non-overlapping, axis-aligned "
      "height-field blocks for 3-axis milling or support-free printing.\n"
      "Exit codes: 0 ok, 1 internal error, 2 usage, 3 unusable input mesh, 4 invalid result, "
      "5 output not writable, 6 solver failure."};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "hfblocks 0.1.0");

  int exit_status = 0;
  hfb::cli::add_registered_commands(app, exit_status);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(hfb::ExitCode::usage);
  } catch (const hfb::Error& e) {
    std::cerr << "hfblocks: error: " << e.what() << '\n';
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    std::cerr << "hfblocks: internal error: " << e.what() << '\n';
    return static_cast<int>(hfb::ExitCode::internal_error);
  }
  return exit_status;
}

}  // namespace

int main(int argc, char** argv) {
  // What run() cannot report itself (it failed to set up, or to write its message).
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hfblocks: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "hfblocks: internal error: unknown exception\n");
  }
  return static_cast<int>(hfb::ExitCode::internal_error);
}
