#pragma once
// Internal helpers of the io module: error messages with a position, whole-token number parsing, and
// line/token scanners over a text held in memory. None of them reads outside the text it was given.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace evenmesh::detail {

/// Throws IoError "<name>:<line>: <message>".
[[noreturn]] void throw_at_line(std::string_view name, std::size_t line, const std::string& message);
/// Throws IoError "<name>: byte <offset>: <message>".
[[noreturn]] void throw_at_byte(std::string_view name, std::size_t offset, const std::string& message);
/// Throws IoError "<name>: <message>".
[[noreturn]] void throw_io(std::string_view name, const std::string& message);

/// A token made printable and short for an error message: quoted, at most 40 characters, bytes outside
/// printable ASCII written as \xNN.
std::string quote_token(std::string_view token);

/// Blank: whitespace other than the newline. '\r' counts as blank, which makes CRLF files read like LF.
constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
constexpr bool is_space(char c) { return is_blank(c) || c == '\n'; }

/// Parses the whole token as a decimal floating-point number (fast_float; a leading '+' is accepted).
/// False if the token is not exactly one number. "nan" and "inf" parse: callers check finiteness.
bool parse_double(std::string_view token, double& out);
/// As parse_double, rounding to float (for values declared as float: parsing them as double would not give
/// back the float a writer printed with shortest round-trip formatting).
bool parse_float(std::string_view token, float& out);
/// Parses the whole token as a decimal integer with an optional sign. False on garbage or overflow.
bool parse_int64(std::string_view token, std::int64_t& out);

/// ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

/// The lines of a text, without their "\n" or "\r\n". Line numbers start at 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  /// The next line; false at the end of the text (a final line without newline is still returned).
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const std::size_t left = text_.size() - pos_;
    const void* nl = std::memchr(begin, '\n', left);
    std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : left;
    pos_ += nl ? len + 1 : len;
    if (len > 0 && begin[len - 1] == '\r') --len;
    line = std::string_view(begin, len);
    ++line_;
    return true;
  }
  /// The number of the line last returned (0 before the first).
  [[nodiscard]] std::size_t line_number() const { return line_; }
  /// Offset in the text of the first byte not yet returned.
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// The blank-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}

  bool next(std::string_view& token) {
    while (p_ != end_ && is_blank(*p_)) ++p_;
    if (p_ == end_) return false;
    const char* begin = p_;
    while (p_ != end_ && !is_blank(*p_)) ++p_;
    token = std::string_view(begin, static_cast<std::size_t>(p_ - begin));
    return true;
  }
  /// What is left of the line, without leading blanks.
  std::string_view rest() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
    return std::string_view(p_, static_cast<std::size_t>(end_ - p_));
  }

 private:
  const char* p_;
  const char* end_;
};

/// Whitespace-separated tokens across lines, with the line number of each token.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text, std::size_t first_line = 1)
      : p_(text.data()), end_(text.data() + text.size()), line_(first_line) {}

  /// The next token; false at the end of the text.
  bool next(std::string_view& token) {
    skip_space();
    if (p_ == end_) return false;
    const char* begin = p_;
    while (p_ != end_ && !is_space(*p_)) ++p_;
    token = std::string_view(begin, static_cast<std::size_t>(p_ - begin));
    token_line_ = line_;
    return true;
  }
  /// Skips to the start of the next line.
  void skip_line() {
    while (p_ != end_ && *p_ != '\n') ++p_;
  }
  /// The line of the last token returned, or of the current position when there was none yet.
  [[nodiscard]] std::size_t token_line() const { return token_line_ ? token_line_ : line_; }
  /// The line of the current position (after trailing whitespace has been skipped, the last line).
  [[nodiscard]] std::size_t line() const { return line_; }
  /// Bytes not yet consumed.
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  /// True when only whitespace is left.
  bool at_end() {
    skip_space();
    return p_ == end_;
  }

 private:
  void skip_space() {
    while (p_ != end_ && is_space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }

  const char* p_;
  const char* end_;
  std::size_t line_;
  std::size_t token_line_ = 0;
};

}  // namespace evenmesh::detail
