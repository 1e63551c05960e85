#include "hfb/shapes/option_checks.hpp"

#include <array>
#include <charconv>

#include "hfb/core/error.hpp"

namespace hfb::shapes::detail {

std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

void require(bool ok, const char* shape, const char* option, double value,
             const std::string& requirement) {
  if (ok) return;
  throw UsageError(std::string(shape) + ": " + option + " = " + format_number(value) +
                   " is out of range: must be " + requirement);
}

void require_in(const char* shape, const char* option, int value, int min, int max) {
  require(value >= min && value <= max, shape, option, value,
          "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

void require_positive(const char* shape, const char* option, double value, double max) {
  require(value > 0.0 && value <= max, shape, option, value,
          "in (0, " + format_number(max) + "] model units");
}

}  // namespace hfb::shapes::detail
