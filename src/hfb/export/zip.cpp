#include "hfb/export/zip.hpp"

#include <cstdint>
#include <fstream>
#include <limits>
#include <zlib.h>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

constexpr std::uint32_t local_header_signature = 0x04034b50;
constexpr std::uint32_t central_header_signature = 0x02014b50;
constexpr std::uint32_t end_record_signature = 0x06054b50;
constexpr std::uint16_t version_needed = 20;  // deflate
constexpr std::uint16_t method_deflate = 8;
constexpr std::uint16_t dos_date_1980_01_01 = (0 << 9) | (1 << 5) | 1;

void put16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}

void put32(std::string& out, std::uint32_t v) {
  put16(out, static_cast<std::uint16_t>(v & 0xffff));
  put16(out, static_cast<std::uint16_t>(v >> 16));
}

// zlib level 2, not its default 6: the cube spike's 3.5 MB 3MF model deflates in 0.023 s
// instead of 0.066 s, to 775 KB instead of 662 KB (as the height maps, heightmap.cpp).
constexpr int deflate_level = 2;

// Raw deflate (no zlib header), as ZIP's method 8 expects.
std::string deflate_raw(const std::string& data) {
  z_stream stream{};
  if (deflateInit2(&stream, deflate_level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw IoError("zlib: cannot start deflate");
  std::string out(deflateBound(&stream, data.size()), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  if (status != Z_STREAM_END) throw IoError("zlib: deflate failed");
  return out;
}

struct Header {
  std::uint32_t crc = 0;
  std::uint32_t compressed = 0;
  std::uint32_t size = 0;
  std::uint32_t offset = 0;
};

// The fields local and central headers share, from "version needed" to "extra length".
void put_common(std::string& out, const std::string& name, const Header& h) {
  put16(out, version_needed);
  put16(out, 0);  // flags
  put16(out, method_deflate);
  put16(out, 0);  // time 00:00:00
  put16(out, dos_date_1980_01_01);
  put32(out, h.crc);
  put32(out, h.compressed);
  put32(out, h.size);
  put16(out, static_cast<std::uint16_t>(name.size()));
  put16(out, 0);  // extra field length
}

std::uint32_t checked_32(std::size_t value) {
  if (value >= std::numeric_limits<std::uint32_t>::max())
    throw UsageError("the archive would exceed 4 GiB, which needs ZIP64 (not written)");
  return static_cast<std::uint32_t>(value);
}

}  // namespace

void write_zip(const std::vector<ZipEntry>& entries, const std::filesystem::path& path) {
  if (entries.size() >= 0xffff) throw UsageError("too many entries for a ZIP without ZIP64");
  std::string archive;
  std::string directory;
  for (const ZipEntry& entry : entries) {
    const std::string packed = deflate_raw(entry.data);
    Header h;
    h.crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(entry.data.data()), checked_32(entry.data.size())));
    h.compressed = checked_32(packed.size());
    h.size = checked_32(entry.data.size());
    h.offset = checked_32(archive.size());
    put32(archive, local_header_signature);
    put_common(archive, entry.name, h);
    archive += entry.name;
    archive += packed;
    put32(directory, central_header_signature);
    put16(directory, version_needed);  // version made by: MS-DOS, 2.0
    put_common(directory, entry.name, h);
    put16(directory, 0);  // comment length
    put16(directory, 0);  // disk number
    put16(directory, 0);  // internal attributes
    put32(directory, 0);  // external attributes
    put32(directory, h.offset);
    directory += entry.name;
  }
  const std::uint32_t directory_offset = checked_32(archive.size());
  archive += directory;
  put32(archive, end_record_signature);
  put16(archive, 0);  // this disk
  put16(archive, 0);  // disk with the directory
  put16(archive, static_cast<std::uint16_t>(entries.size()));
  put16(archive, static_cast<std::uint16_t>(entries.size()));
  put32(archive, checked_32(directory.size()));
  put32(archive, directory_offset);
  put16(archive, 0);  // comment length
  std::ofstream file(path, std::ios::binary);
  file.write(archive.data(), static_cast<std::streamsize>(archive.size()));
  if (!file) throw IoError("cannot write '" + path.string() + "'");
}

}  // namespace hfb
