#include "hfb/core/units.hpp"

#include <array>
#include <utility>

namespace hfb {
namespace {
constexpr std::array<std::pair<std::string_view, double>, 4> unit_table = {
    {{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}, {"in", 25.4}}};
}

double millimetres_per_unit(Unit unit) {
  return unit_table[static_cast<int>(unit)].second;
}

std::string_view to_string(Unit unit) {
  return unit_table[static_cast<int>(unit)].first;
}

std::optional<Unit> parse_unit(std::string_view text) {
  for (int i = 0; i < static_cast<int>(unit_table.size()); ++i) {
    if (unit_table[i].first == text) return static_cast<Unit>(i);
  }
  return std::nullopt;
}

}  // namespace hfb
