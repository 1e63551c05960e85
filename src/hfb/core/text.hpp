// Small helpers for the messages and log lines the stages compose.
#pragma once

#include <string>
#include <vector>

namespace hfb {

/// `parts` with `separator` between each two; empty for no parts.
inline std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i > 0 ? separator : "") + parts[i];
  return text;
}

}  // namespace hfb
