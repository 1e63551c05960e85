// Internal to the shapes stage: range checks for shape options, with messages that name the
// shape and the option as the registry and the CLI spell them.
#pragma once

#include <string>

namespace hfb::shapes::detail {

/// Throws UsageError "<shape>: <option> = <value> is out of range: must be <requirement>"
/// unless `ok`.
void require(bool ok, const char* shape, const char* option, double value,
             const std::string& requirement);

/// Checks min <= value <= max.
void require_in(const char* shape, const char* option, int value, int min, int max);
/// Checks 0 < value <= max.
void require_positive(const char* shape, const char* option, double value, double max = 1e6);

/// Formats a number the way the registry prints defaults (shortest round-trip form).
std::string format_number(double value);

}  // namespace hfb::shapes::detail
