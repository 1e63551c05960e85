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

CLI::Option* add_fill_holes_flag(CLI::App& command, bool& fill_holes) {
  return command.add_flag(
      "--fill-holes", fill_holes,
      "Close each hole of an open model (a loop of edges with one face) with triangles on its "
      "boundary, flat or spanned like a drum, instead of refusing the model; this adds "
      "material the model does not have (docs/mesh.md, \"Filling holes\")");
}

}  // namespace hfb::cli
