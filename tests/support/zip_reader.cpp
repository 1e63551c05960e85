#include "support/zip_reader.hpp"

#include <cstdint>
#include <stdexcept>
#include <zlib.h>

#include "support/support.hpp"

namespace hfb::test {
namespace {

std::uint32_t get16(const std::string& s, std::size_t at) {
  if (at + 2 > s.size()) throw std::runtime_error("zip: truncated");
  return static_cast<unsigned char>(s[at]) | static_cast<unsigned char>(s[at + 1]) << 8;
}

std::uint32_t get32(const std::string& s, std::size_t at) {
  return get16(s, at) | get16(s, at + 2) << 16;
}

std::string inflate_raw(const std::string& packed, std::size_t size) {
  std::string out(size, '\0');
  z_stream stream{};
  if (inflateInit2(&stream, -15) != Z_OK) throw std::runtime_error("zip: inflateInit2 failed");
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  stream.avail_in = static_cast<uInt>(packed.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = inflate(&stream, Z_FINISH);
  const auto produced = stream.total_out;
  inflateEnd(&stream);
  if (status != Z_STREAM_END || produced != size) throw std::runtime_error("zip: bad deflate data");
  return out;
}

}  // namespace

std::map<std::string, std::string> read_zip(const std::filesystem::path& path) {
  const std::string zip = read_file(path);
  if (zip.size() < 22) throw std::runtime_error("zip: too short");
  const std::size_t end = zip.size() - 22;  // no archive comment
  if (get32(zip, end) != 0x06054b50) throw std::runtime_error("zip: no end record");
  const std::uint32_t count = get16(zip, end + 10);
  std::size_t at = get32(zip, end + 16);
  std::map<std::string, std::string> entries;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (get32(zip, at) != 0x02014b50) throw std::runtime_error("zip: bad central header");
    const std::uint32_t method = get16(zip, at + 10);
    const std::uint32_t crc = get32(zip, at + 16);
    const std::uint32_t packed_size = get32(zip, at + 20);
    const std::uint32_t size = get32(zip, at + 24);
    const std::uint32_t name_length = get16(zip, at + 28);
    const std::uint32_t skip = get16(zip, at + 30) + get16(zip, at + 32);
    const std::uint32_t local = get32(zip, at + 42);
    const std::string name = zip.substr(at + 46, name_length);
    at += 46 + name_length + skip;
    if (get32(zip, local) != 0x04034b50) throw std::runtime_error("zip: bad local header");
    const std::size_t data = local + 30 + get16(zip, local + 26) + get16(zip, local + 28);
    const std::string packed = zip.substr(data, packed_size);
    const std::string content = method == 8 ? inflate_raw(packed, size) : packed;
    if (crc32(0, reinterpret_cast<const Bytef*>(content.data()), content.size()) != crc)
      throw std::runtime_error("zip: CRC mismatch in " + name);
    entries[name] = content;
  }
  return entries;
}

}  // namespace hfb::test
