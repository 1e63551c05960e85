// Meshes carry no units: a Unit says what one model unit is, for every physical size given
// in options and reports.
#pragma once

#include <optional>
#include <string_view>

namespace hfb {

enum class Unit { mm, cm, m, in };

/// Millimetres in one model unit.
double millimetres_per_unit(Unit unit);
/// "mm", "cm", "m" or "in".
std::string_view to_string(Unit unit);
std::optional<Unit> parse_unit(std::string_view text);

}  // namespace hfb
