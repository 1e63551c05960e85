// Internal to the mesh file readers and writers (io.cpp and *_format.cpp): tokenising text,
// reading binary records without trusting declared sizes, and exact number formatting.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "hfb/mesh/mesh.hpp"

namespace hfb::format {

/// A malformed file. The message says where ("line 12: ..."); io.cpp prefixes the file name.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a whole token as a double. Accepts a leading '+', "nan" and "inf" (reported later as
/// non-finite); values too large for a double become infinite.
std::optional<double> parse_double(std::string_view token);
/// Parses a whole token as a signed integer.
std::optional<std::int64_t> parse_integer(std::string_view token);

/// Splits text into lines and blank-separated tokens, counting lines for error messages.
class TextScanner {
 public:
  /// Text from `comment` to the end of a line is ignored ('\0': no comments).
  explicit TextScanner(std::string_view text, char comment = '\0')
      : text_(text), comment_(comment) {}

  /// Next token on the current line; empty at the end of the line.
  std::string_view line_token();
  /// Next token, moving to later lines as needed; empty at the end of the text.
  std::string_view token();
  /// Moves to the start of the next line; false when there is none.
  bool next_line();
  [[nodiscard]] bool at_end() const { return position_ >= text_.size(); }
  /// 1-based number of the current line.
  [[nodiscard]] long line() const { return line_; }
  /// Bytes not yet consumed.
  [[nodiscard]] std::size_t remaining() const { return text_.size() - position_; }
  /// Everything after the current line (used where a text header precedes binary data).
  [[nodiscard]] std::string_view rest_after_line() const;

  /// Throws FormatError "line N: <what>".
  [[noreturn]] void fail(const std::string& what) const;
  double number(std::string_view what);
  std::int64_t integer(std::string_view what);
  double line_number(std::string_view what);
  std::int64_t line_integer(std::string_view what);

 private:
  void skip_blanks();

  std::string_view text_;
  char comment_;
  std::size_t position_ = 0;
  long line_ = 1;
};

/// Reads fixed-size binary values in a given byte order; every read checks the bytes left.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, bool big_endian) : bytes_(bytes), big_endian_(big_endian) {}

  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - position_; }
  /// Throws FormatError when fewer than `count` bytes are left.
  void require(std::uint64_t count, std::string_view what) const;
  void skip(std::size_t count, std::string_view what);

  template <class T>
  T read(std::string_view what) {
    require(sizeof(T), what);
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    if (big_endian_ != host_is_big_endian()) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  static bool host_is_big_endian();

 private:
  std::string_view bytes_;
  bool big_endian_;
  std::size_t position_ = 0;
};

/// Appends fixed-size values in little-endian byte order.
template <class T>
void append_little_endian(std::string& out, T value) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (ByteReader::host_is_big_endian()) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

/// Appends the shortest decimal text that reads back as exactly `value`.
void append_double(std::string& out, double value);
void append_integer(std::string& out, std::int64_t value);
/// Appends the point's three coordinates (append_double), separated by spaces.
void append_point(std::string& out, const Vec3& p);
/// Appends the triangle's three vertex indices plus `base` (1 for OBJ), each after a space.
void append_triangle(std::string& out, const Triangle& t, int base);

}  // namespace hfb::format
