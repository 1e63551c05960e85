// A minimal ZIP archive writer (PKWARE APPNOTE 6.3: local headers, central directory, end
// record; deflate through zlib, no ZIP64, no encryption) for the 3MF package. Entries carry a
// fixed time stamp (1980-01-01 00:00) so that the same content gives the same bytes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hfb {

struct ZipEntry {
  std::string name;  ///< path inside the archive, '/' separated, no leading '/'
  std::string data;  ///< the file's bytes
};

/// Writes `entries` in the order given, deflated. Throws IoError when the file cannot be
/// written and UsageError when the archive would need ZIP64 (4 GiB or 65535 entries).
void write_zip(const std::vector<ZipEntry>& entries, const std::filesystem::path& path);

}  // namespace hfb
