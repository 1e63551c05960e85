#include "commands.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace hfb::cli {
namespace {
std::vector<std::pair<int, AddCommand>>& registry() {
  static std::vector<std::pair<int, AddCommand>> commands;
  return commands;
}
}  // namespace

bool register_command(int rank, AddCommand add) {
  registry().emplace_back(rank, add);
  return true;
}

void add_registered_commands(CLI::App& root, int& exit_status) {
  auto commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [rank, add] : commands) add(root, exit_status);
}

void add_unit_option(CLI::App& command, Unit& unit) {
  command
      .add_option_function<std::string>(
          "--unit", [&unit](const std::string& text) { unit = *parse_unit(text); },
          "What one model unit is, for every physical size in options and reports")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->default_str("mm");
}

void add_repair_flags(CLI::App& command, LoadOptions& load) {
  command.add_flag(
      "--fill-holes", load.fill_holes,
      "Close each hole of an open model (a loop of edges with one face) with triangles on its "
      "boundary, flat or spanned like a drum, instead of refusing the model; this adds "
      "material the model does not have (docs/mesh.md, \"Filling holes\")");
  command.add_flag(
      "--repair-scan", load.repair_scan,
      "Repair what raw and decimated scans have instead of refusing the model: cut out the "
      "faces around non-manifold edges and vertices within a part and close the cut with faired "
      "patches, remove specks (parts enclosing under 1e-5 of the largest part's volume) and "
      "remesh the faces around places where a part passes through itself; this changes the "
      "surface there (docs/mesh.md, \"Repairing scans\")");
}

}  // namespace hfb::cli
