#include "hfb/mesh/format_support.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <system_error>

namespace hfb::format {
namespace {
bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
}  // namespace

std::optional<double> parse_double(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return std::nullopt;
  double value = 0.0;
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  if (stop != end) return std::nullopt;
  if (error == std::errc::result_out_of_range) {
    // from_chars leaves the value unset on overflow and underflow; strtod tells them apart.
    const std::string copy(token);
    return std::strtod(copy.c_str(), nullptr);
  }
  if (error != std::errc()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  if (token.empty() || stop != end || error != std::errc()) return std::nullopt;
  return value;
}

void TextScanner::skip_blanks() {
  while (position_ < text_.size() && is_blank(text_[position_])) ++position_;
  if (comment_ != '\0' && position_ < text_.size() && text_[position_] == comment_) {
    while (position_ < text_.size() && text_[position_] != '\n') ++position_;
  }
}

std::string_view TextScanner::line_token() {
  skip_blanks();
  const std::size_t start = position_;
  while (position_ < text_.size() && !is_blank(text_[position_]) && text_[position_] != '\n' &&
         !(comment_ != '\0' && text_[position_] == comment_)) {
    ++position_;
  }
  return text_.substr(start, position_ - start);
}

std::string_view TextScanner::token() {
  for (;;) {
    const std::string_view t = line_token();
    if (!t.empty() || !next_line()) return t;
  }
}

bool TextScanner::next_line() {
  const std::size_t newline = text_.find('\n', position_);
  if (newline == std::string_view::npos) {
    position_ = text_.size();
    return false;
  }
  position_ = newline + 1;
  ++line_;
  return true;
}

std::string_view TextScanner::rest_after_line() const {
  const std::size_t newline = text_.find('\n', position_);
  return newline == std::string_view::npos ? std::string_view() : text_.substr(newline + 1);
}

void TextScanner::fail(const std::string& what) const {
  throw FormatError("line " + std::to_string(line_) + ": " + what);
}

double TextScanner::number(std::string_view what) {
  const std::string_view t = token();
  if (const auto value = parse_double(t)) return *value;
  fail(t.empty()
           ? "unexpected end of file, expected " + std::string(what)
           : "expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
}

std::int64_t TextScanner::integer(std::string_view what) {
  const std::string_view t = token();
  if (const auto value = parse_integer(t)) return *value;
  fail(t.empty()
           ? "unexpected end of file, expected " + std::string(what)
           : "expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
}

double TextScanner::line_number(std::string_view what) {
  const std::string_view t = line_token();
  if (const auto value = parse_double(t)) return *value;
  fail(t.empty()
           ? "missing " + std::string(what)
           : "expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
}

std::int64_t TextScanner::line_integer(std::string_view what) {
  const std::string_view t = line_token();
  if (const auto value = parse_integer(t)) return *value;
  fail(t.empty()
           ? "missing " + std::string(what)
           : "expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
}

void ByteReader::require(std::uint64_t count, std::string_view what) const {
  if (count > remaining()) {
    throw FormatError("file ends early: " + std::string(what) + " needs " + std::to_string(count) +
                      " bytes, only " + std::to_string(remaining()) + " left");
  }
}

void ByteReader::skip(std::size_t count, std::string_view what) {
  require(count, what);
  position_ += count;
}

bool ByteReader::host_is_big_endian() {
  return std::endian::native == std::endian::big;
}

void append_double(std::string& out, double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  (void)error;  // 32 characters always suffice for the shortest round-trip form
  out.append(buffer, end);
}

void append_integer(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  (void)error;
  out.append(buffer, end);
}

void append_point(std::string& out, const Vec3& p) {
  append_double(out, p.x());
  out += ' ';
  append_double(out, p.y());
  out += ' ';
  append_double(out, p.z());
}

void append_triangle(std::string& out, const Triangle& t, int base) {
  for (int v : t) {
    out += ' ';
    append_integer(out, v + base);
  }
}

}  // namespace hfb::format
