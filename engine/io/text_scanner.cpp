#include "engine/io/text_scanner.h"

#include "engine/core/error.h"

#include <fast_float/fast_float.h>

#include <charconv>
#include <limits>

namespace evenmesh::detail {

void throw_at_line(std::string_view name, std::size_t line, const std::string& message) {
  throw IoError(std::string(name) + ":" + std::to_string(line) + ": " + message);
}

void throw_at_byte(std::string_view name, std::size_t offset, const std::string& message) {
  throw IoError(std::string(name) + ": byte " + std::to_string(offset) + ": " + message);
}

void throw_io(std::string_view name, const std::string& message) { throw IoError(std::string(name) + ": " + message); }

std::string quote_token(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (token.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

namespace {

template <class T>
bool parse_real(std::string_view token, T& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  // fast_float (like std::from_chars) rejects a leading '+', which some writers emit.
  if (first != last && *first == '+') {
    ++first;
    if (first == last || *first == '-' || *first == '+') return false;
  }
  if (first == last) return false;
  const auto result = fast_float::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last;
}

}  // namespace

bool parse_double(std::string_view token, double& out) { return parse_real(token, out); }
bool parse_float(std::string_view token, float& out) { return parse_real(token, out); }

bool parse_int64(std::string_view token, std::int64_t& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') {
    ++first;
    if (first == last || *first == '-') return false;
  }
  if (first == last) return false;
  const auto result = std::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace evenmesh::detail
