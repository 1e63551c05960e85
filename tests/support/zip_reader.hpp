// Reading back ZIP archives (3MF packages) in tests: an independent reader that walks the
// central directory, inflates each entry with zlib and checks its CRC-32.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace hfb::test {

/// Every entry of the archive by name, in the archive's order of names. Throws
/// std::runtime_error naming the problem when the archive is malformed or a CRC differs.
std::map<std::string, std::string> read_zip(const std::filesystem::path& path);

}  // namespace hfb::test
