// PLY (Stanford polygon file format): ascii, binary_little_endian and binary_big_endian.
//
// The body is read element by element in header order through a "source" (binary with or without byte
// swapping, or ASCII tokens) so that one generic reader per role (vertices, faces, triangle strips,
// skipped elements) serves all encodings. The common binary layouts (fixed-size vertex records, face lists
// with nothing else) have tight loops of their own: they are what large files use.

#include "engine/io/io_internal.h"
#include "engine/io/ply_ranges.h"
#include "engine/io/text_scanner.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>

namespace evenmesh::detail {
namespace {

// ---------------------------------------------------------------------------------------------------------
// Header

enum class PlyType : std::uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

constexpr std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

constexpr bool is_integer(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

struct TypeName {
  std::string_view name;
  PlyType type;
};
constexpr std::array<TypeName, 16> kTypeNames = {{{"char", PlyType::kInt8},
                                                  {"uchar", PlyType::kUint8},
                                                  {"short", PlyType::kInt16},
                                                  {"ushort", PlyType::kUint16},
                                                  {"int", PlyType::kInt32},
                                                  {"uint", PlyType::kUint32},
                                                  {"float", PlyType::kFloat32},
                                                  {"double", PlyType::kFloat64},
                                                  {"int8", PlyType::kInt8},
                                                  {"uint8", PlyType::kUint8},
                                                  {"int16", PlyType::kInt16},
                                                  {"uint16", PlyType::kUint16},
                                                  {"int32", PlyType::kInt32},
                                                  {"uint32", PlyType::kUint32},
                                                  {"float32", PlyType::kFloat32},
                                                  {"float64", PlyType::kFloat64}}};

bool parse_type(std::string_view s, PlyType& t) {
  for (const TypeName& e : kTypeNames)
    if (e.name == s) {
      t = e.type;
      return true;
    }
  return false;
}

std::string_view type_name(PlyType t) {
  for (const TypeName& e : kTypeNames)
    if (e.type == t) return e.name;
  return "?";
}

/// The smallest and largest value of an integer type.
std::pair<std::int64_t, std::int64_t> type_range(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
      return {-128, 127};
    case PlyType::kUint8:
      return {0, 255};
    case PlyType::kInt16:
      return {-32768, 32767};
    case PlyType::kUint16:
      return {0, 65535};
    case PlyType::kInt32:
      return {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
    case PlyType::kUint32:
      return {0, std::numeric_limits<std::uint32_t>::max()};
    default:
      return {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()};
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the value type; for a list, the item type
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  // header line, for messages

  [[nodiscard]] bool fixed_size() const {
    return std::none_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.is_list; });
  }
  /// Bytes of one binary record with every list empty (the record size when fixed_size()).
  [[nodiscard]] std::size_t min_binary_size() const {
    std::size_t n = 0;
    for (const PlyProperty& p : properties) n += type_size(p.is_list ? p.count_type : p.type);
    return n;
  }
  [[nodiscard]] int find(std::string_view property) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == property) return static_cast<int>(i);
    return -1;
  }
};

enum class Encoding { kAscii, kBinaryLittle, kBinaryBig };

struct PlyHeader {
  Encoding encoding = Encoding::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
  std::size_t data_line = 0;    // the line number of that byte (ASCII)
};

PlyHeader parse_header(std::string_view text, std::string_view name) {
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line) || line != "ply") {
    // Tolerate trailing blanks after the magic, but nothing else.
    Tokens t(line);
    std::string_view magic;
    if (!(t.next(magic) && magic == "ply" && t.rest().empty()))
      throw_io(name, "not a PLY file (the first line is not 'ply')");
  }
  PlyHeader header;
  bool have_format = false;
  auto fail = [&](const std::string& message) { throw_at_line(name, lines.line_number(), message); };
  while (lines.next(line)) {
    Tokens tokens(line);
    std::string_view kw;
    if (!tokens.next(kw)) continue;
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      if (!tokens.rest().empty()) fail("unexpected text after 'end_header'");
      if (!have_format) fail("the header has no 'format' line");
      header.data_offset = lines.position();
      header.data_line = lines.line_number() + 1;
      return header;
    }
    if (kw == "format") {
      std::string_view enc, version;
      if (!tokens.next(enc) || !tokens.next(version)) fail("expected 'format <encoding> 1.0'");
      if (enc == "ascii") {
        header.encoding = Encoding::kAscii;
      } else if (enc == "binary_little_endian") {
        header.encoding = Encoding::kBinaryLittle;
      } else if (enc == "binary_big_endian") {
        header.encoding = Encoding::kBinaryBig;
      } else {
        fail("unknown PLY encoding " + quote_token(enc));
      }
      double v;
      if (!parse_double(version, v)) fail("invalid PLY version " + quote_token(version));
      have_format = true;
    } else if (kw == "element") {
      std::string_view element_name, count;
      if (!tokens.next(element_name) || !tokens.next(count)) fail("expected 'element <name> <count>'");
      std::int64_t n;
      if (!parse_int64(count, n) || n < 0) fail("invalid element count " + quote_token(count));
      if (!tokens.rest().empty()) fail("unexpected text after the element count");
      header.elements.push_back({std::string(element_name), static_cast<std::uint64_t>(n), {}, lines.line_number()});
    } else if (kw == "property") {
      if (header.elements.empty()) fail("'property' before any 'element'");
      PlyProperty p;
      std::string_view a, b;
      if (!tokens.next(a)) fail("expected 'property <type> <name>'");
      if (a == "list") {
        std::string_view count_type, item_type;
        if (!tokens.next(count_type) || !tokens.next(item_type) || !tokens.next(b))
          fail("expected 'property list <count type> <item type> <name>'");
        if (!parse_type(count_type, p.count_type)) fail("unknown property type " + quote_token(count_type));
        if (!is_integer(p.count_type)) fail("list count type must be an integer type");
        if (!parse_type(item_type, p.type)) fail("unknown property type " + quote_token(item_type));
        p.is_list = true;
      } else {
        if (!parse_type(a, p.type)) fail("unknown property type " + quote_token(a));
        if (!tokens.next(b)) fail("expected 'property <type> <name>'");
      }
      if (!tokens.rest().empty()) fail("unexpected text after the property name");
      p.name = std::string(b);
      header.elements.back().properties.push_back(std::move(p));
    } else {
      fail("unknown header line starting with " + quote_token(kw));
    }
  }
  throw_io(name, "the header has no 'end_header' line");
}

// ---------------------------------------------------------------------------------------------------------
// Sources: where property values come from.

template <class T, bool Swap>
T load(const std::byte* p) {
  if constexpr (sizeof(T) == 1) {
    return std::bit_cast<T>(*p);
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof u);
    if constexpr (Swap) {
      if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
      if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    }
    return std::bit_cast<T>(u);
  }
}

template <bool Swap>
double load_real(const std::byte* p, PlyType t) {
  switch (t) {
    case PlyType::kInt8:
      return load<std::int8_t, Swap>(p);
    case PlyType::kUint8:
      return load<std::uint8_t, Swap>(p);
    case PlyType::kInt16:
      return load<std::int16_t, Swap>(p);
    case PlyType::kUint16:
      return load<std::uint16_t, Swap>(p);
    case PlyType::kInt32:
      return load<std::int32_t, Swap>(p);
    case PlyType::kUint32:
      return load<std::uint32_t, Swap>(p);
    case PlyType::kFloat32:
      return load<float, Swap>(p);
    case PlyType::kFloat64:
      return load<double, Swap>(p);
  }
  return 0;
}

template <bool Swap>
std::int64_t load_integer(const std::byte* p, PlyType t) {
  switch (t) {
    case PlyType::kInt8:
      return load<std::int8_t, Swap>(p);
    case PlyType::kUint8:
      return load<std::uint8_t, Swap>(p);
    case PlyType::kInt16:
      return load<std::int16_t, Swap>(p);
    case PlyType::kUint16:
      return load<std::uint16_t, Swap>(p);
    case PlyType::kInt32:
      return load<std::int32_t, Swap>(p);
    case PlyType::kUint32:
      return load<std::uint32_t, Swap>(p);
    default:
      return 0;  // callers only ask for integer types (checked against the header)
  }
}

template <bool Swap>
class BinarySource {
 public:
  static constexpr bool kBinary = true;

  BinarySource(std::span<const std::byte> data, std::size_t offset, std::string_view name)
      : base_(data.data()), p_(data.data() + offset), end_(data.data() + data.size()), name_(name) {}

  void begin_element(const PlyElement& e) { element_ = &e; }
  [[noreturn]] void eof() const {
    throw_at_byte(name_, offset(), "unexpected end of file in element '" + element_->name + "'");
  }
  /// Throws IoError at the byte offset of the value read last.
  [[noreturn]] void fail(const std::string& message) const { throw_at_byte(name_, value_offset_, message); }
  [[noreturn]] void fail_at(const std::byte* p, const std::string& message) const {
    throw_at_byte(name_, static_cast<std::size_t>(p - base_), message);
  }

  [[nodiscard]] std::size_t offset() const { return static_cast<std::size_t>(p_ - base_); }
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  double real(PlyType t) {
    const std::size_t n = type_size(t);
    if (remaining() < n) eof();
    value_offset_ = offset();
    const double v = load_real<Swap>(p_, t);
    p_ += n;
    return v;
  }
  std::int64_t integer(PlyType t) {
    const std::size_t n = type_size(t);
    if (remaining() < n) eof();
    value_offset_ = offset();
    const std::int64_t v = load_integer<Swap>(p_, t);
    p_ += n;
    return v;
  }
  void skip(PlyType t) { skip_bytes(type_size(t)); }
  void skip_n(PlyType t, std::uint64_t n) {
    if (n > remaining() / type_size(t)) eof();
    p_ += n * type_size(t);
  }
  void skip_bytes(std::size_t n) {
    if (remaining() < n) eof();
    p_ += n;
  }
  /// An upper bound on the records of `e` that the rest of the data can hold.
  [[nodiscard]] std::uint64_t max_records(const PlyElement& e, std::size_t extra_bytes = 0) const {
    const std::size_t size = e.min_binary_size() + extra_bytes;
    return size == 0 ? std::numeric_limits<std::uint64_t>::max() : remaining() / size;
  }

  // Raw access for the fast paths.
  [[nodiscard]] const std::byte* cursor() const { return p_; }
  [[nodiscard]] const std::byte* end() const { return end_; }
  /// Moves the cursor forward to p (at most end()).
  void advance_to(const std::byte* p) { p_ = p; }
  [[noreturn]] void eof_at(const std::byte* p) {
    p_ = p;
    eof();
  }
  /// Skips `count` records of `stride` bytes; at the end of the data, fails at the first incomplete record.
  void skip_records(std::uint64_t count, std::size_t stride) {
    if (count > remaining() / stride) eof_at(p_ + remaining() / stride * stride);
    p_ += count * stride;
  }

 private:
  const std::byte* base_;
  const std::byte* p_;
  const std::byte* end_;
  std::string_view name_;
  const PlyElement* element_ = nullptr;
  std::size_t value_offset_ = 0;
};

class AsciiSource {
 public:
  static constexpr bool kBinary = false;

  AsciiSource(std::string_view text, std::size_t first_line, std::string_view name)
      : tokens_(text, first_line), name_(name) {}

  void begin_element(const PlyElement& e) { element_ = &e; }
  [[noreturn]] void fail(const std::string& message) const { throw_at_line(name_, tokens_.token_line(), message); }

  double real(PlyType t) {
    const std::string_view tok = token();
    if (t == PlyType::kFloat32) {
      float f;
      if (!parse_float(tok, f)) fail("invalid number " + quote_token(tok));
      return f;
    }
    if (t == PlyType::kFloat64) {
      double d;
      if (!parse_double(tok, d)) fail("invalid number " + quote_token(tok));
      return d;
    }
    return static_cast<double>(checked_integer(tok, t));
  }
  std::int64_t integer(PlyType t) { return checked_integer(token(), t); }
  void skip(PlyType t) {
    if (is_integer(t)) {
      integer(t);
    } else {
      real(t);
    }
  }
  void skip_n(PlyType t, std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) skip(t);
  }
  [[nodiscard]] std::uint64_t max_records(const PlyElement& e, std::size_t extra_values = 0) const {
    // Every value takes at least two characters ("0 ").
    return tokens_.remaining() / (2 * (std::max<std::size_t>(e.properties.size(), 1) + extra_values));
  }
  bool at_end() { return tokens_.at_end(); }
  [[nodiscard]] std::size_t line() const { return tokens_.line(); }

 private:
  std::string_view token() {
    std::string_view t;
    if (!tokens_.next(t)) fail("unexpected end of file in element '" + element_->name + "'");
    return t;
  }
  std::int64_t checked_integer(std::string_view tok, PlyType t) {
    std::int64_t v;
    if (!parse_int64(tok, v)) fail("invalid integer " + quote_token(tok));
    const auto [lo, hi] = type_range(t);
    if (v < lo || v > hi) fail("value " + std::to_string(v) + " out of range for type " + std::string(type_name(t)));
    return v;
  }

  TokenStream tokens_;
  std::string_view name_;
  const PlyElement* element_ = nullptr;
};

// ---------------------------------------------------------------------------------------------------------
// Generic element readers

template <class Source>
void skip_property(Source& src, const PlyProperty& p, const PlyElement& e) {
  if (!p.is_list) {
    src.skip(p.type);
    return;
  }
  const std::int64_t n = src.integer(p.count_type);
  if (n < 0) src.fail("negative list length " + std::to_string(n) + " in element '" + e.name + "'");
  src.skip_n(p.type, static_cast<std::uint64_t>(n));
}

template <class Source>
void skip_element(Source& src, const PlyElement& e) {
  if (e.properties.empty()) return;
  if constexpr (Source::kBinary) {
    if (e.fixed_size()) {
      src.skip_records(e.count, e.min_binary_size());
      return;
    }
  }
  for (std::uint64_t i = 0; i < e.count; ++i)
    for (const PlyProperty& p : e.properties) skip_property(src, p, e);
}

template <class Source>
void read_vertices(Source& src, const PlyElement& e, const std::array<int, 3>& xyz, std::vector<Vec3>& out) {
  std::vector<int> role(e.properties.size(), -1);
  for (int k = 0; k < 3; ++k) role[static_cast<std::size_t>(xyz[static_cast<std::size_t>(k)])] = k;
  reserve_bulk(out, static_cast<std::size_t>(std::min(e.count, src.max_records(e))));
  for (std::uint64_t i = 0; i < e.count; ++i) {
    Vec3 p;
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      const PlyProperty& prop = e.properties[j];
      if (role[j] < 0) {
        skip_property(src, prop, e);
        continue;
      }
      const double v = src.real(prop.type);
      if (!std::isfinite(v)) src.fail("non-finite coordinate in vertex " + std::to_string(i));
      p[role[j]] = v;
    }
    out.push_back(p);
  }
}

/// Fan triangulation of one face, corner by corner.
class FanBuilder {
 public:
  void add(std::uint32_t c, std::vector<Triangle>& out) {
    if (n_ == 0) {
      first_ = c;
    } else if (n_ >= 2) {
      out.push_back({first_, previous_, c});
    }
    previous_ = c;
    ++n_;
  }
  void finish(ReadReport& report) {
    if (n_ < 3) {
      ++report.faces_dropped_too_small;
    } else if (n_ > 3) {
      ++report.polygons_triangulated;
      report.triangles_from_polygons += n_ - 2;
    }
    n_ = 0;
  }

 private:
  std::uint32_t first_ = 0, previous_ = 0;
  std::size_t n_ = 0;
};

template <class Source>
[[noreturn]] void index_out_of_range(Source& src, const char* what, std::uint64_t record, std::int64_t index,
                                     std::uint32_t num_vertices) {
  src.fail(std::string(what) + " " + std::to_string(record) + ": index " + std::to_string(index) +
           " out of range (file has " + std::to_string(num_vertices) + " vertices)");
}

template <class Source>
void read_faces(Source& src, const PlyElement& e, std::size_t list, std::uint32_t nv, TriangleSoup& soup,
                ReadReport& report) {
  const PlyProperty& lp = e.properties[list];
  reserve_bulk(soup.triangles,
               soup.triangles.size() + static_cast<std::size_t>(std::min(
                                           e.count, src.max_records(e, Source::kBinary ? 3 * type_size(lp.type) : 3))));
  FanBuilder fan;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      if (j != list) {
        skip_property(src, e.properties[j], e);
        continue;
      }
      const std::int64_t n = src.integer(lp.count_type);
      if (n < 0) src.fail("negative list length " + std::to_string(n) + " in face " + std::to_string(i));
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t idx = src.integer(lp.type);
        if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv) index_out_of_range(src, "face", i, idx, nv);
        fan.add(static_cast<std::uint32_t>(idx), soup.triangles);
      }
      fan.finish(report);
    }
  }
}

/// Triangle strips: in each strip triangle k is (s[k], s[k+1], s[k+2]), the first two swapped when k is odd
/// (which keeps the orientation consistent); triangles with a repeated index are dropped.
class StripDecoder {
 public:
  void restart() { n_ = 0; }
  void add(std::uint32_t c, TriangleSoup& soup, ReadReport& report) {
    if (n_ >= 2) {
      const std::size_t k = n_ - 2;
      if (a_ == b_ || b_ == c || a_ == c) {
        ++report.strip_degenerate_dropped;
      } else {
        soup.triangles.push_back(k % 2 == 0 ? Triangle{a_, b_, c} : Triangle{b_, a_, c});
        ++report.strip_triangles;
      }
    }
    a_ = b_;
    b_ = c;
    ++n_;
  }

 private:
  std::uint32_t a_ = 0, b_ = 0;
  std::size_t n_ = 0;
};

template <class Source>
void read_strips(Source& src, const PlyElement& e, std::size_t list, std::uint32_t nv, TriangleSoup& soup,
                 ReadReport& report) {
  const PlyProperty& lp = e.properties[list];
  for (std::uint64_t i = 0; i < e.count; ++i) {
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      if (j != list) {
        skip_property(src, e.properties[j], e);
        continue;
      }
      const std::int64_t n = src.integer(lp.count_type);
      if (n < 0) src.fail("negative list length " + std::to_string(n) + " in strip " + std::to_string(i));
      StripDecoder strip;
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t idx = src.integer(lp.type);
        if (idx == -1 || (lp.type == PlyType::kUint32 && idx == std::numeric_limits<std::uint32_t>::max())) {
          strip.restart();
          continue;
        }
        if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv) index_out_of_range(src, "strip", i, idx, nv);
        strip.add(static_cast<std::uint32_t>(idx), soup, report);
      }
    }
  }
}

/// The `edge` element: each record's vertex1 and vertex2 (other properties skipped), as feature edges.
template <class Source>
void read_edges(Source& src, const PlyElement& e, const std::array<int, 2>& ends, std::uint32_t nv,
                std::vector<std::array<std::uint32_t, 2>>& out) {
  reserve_bulk(out, out.size() + static_cast<std::size_t>(std::min(e.count, src.max_records(e))));
  for (std::uint64_t i = 0; i < e.count; ++i) {
    std::array<std::uint32_t, 2> edge{0, 0};
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      const int end = static_cast<int>(j) == ends[0] ? 0 : static_cast<int>(j) == ends[1] ? 1 : -1;
      if (end < 0) {
        skip_property(src, e.properties[j], e);
        continue;
      }
      const std::int64_t idx = src.integer(e.properties[j].type);
      if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv) index_out_of_range(src, "edge", i, idx, nv);
      edge[static_cast<std::size_t>(end)] = static_cast<std::uint32_t>(idx);
    }
    out.push_back(edge);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Binary fast paths

/// Fixed-size vertex records whose x, y and z all have type T. Returns the index of the first vertex
/// with a non-finite coordinate, or n.
template <class T, bool Swap>
std::size_t load_positions(const std::byte* p, std::size_t stride, const std::array<std::size_t, 3>& at, Vec3* out,
                           std::size_t n) {
  for (std::size_t i = 0; i < n; ++i, p += stride) {
    const double x = static_cast<double>(load<T, Swap>(p + at[0]));
    const double y = static_cast<double>(load<T, Swap>(p + at[1]));
    const double z = static_cast<double>(load<T, Swap>(p + at[2]));
    if constexpr (std::is_floating_point_v<T>) {
      if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) return i;
    }
    out[i] = Vec3(x, y, z);
  }
  return n;
}

template <bool Swap>
void read_vertices_fixed(BinarySource<Swap>& src, const PlyElement& e, const std::array<int, 3>& xyz,
                         std::vector<Vec3>& out) {
  const std::size_t stride = e.min_binary_size();
  if (e.count > src.remaining() / stride) src.skip_records(e.count, stride);  // throws at the first incomplete one
  const auto n = static_cast<std::size_t>(e.count);
  std::array<std::size_t, 3> at{};
  std::array<PlyType, 3> type{};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto j = static_cast<std::size_t>(xyz[k]);
    for (std::size_t q = 0; q < j; ++q) at[k] += type_size(e.properties[q].type);
    type[k] = e.properties[j].type;
  }
  const std::size_t base = out.size();
  reserve_bulk(out, base + n);
  out.resize(base + n);
  Vec3* dst = out.data() + base;
  const std::byte* const data = src.cursor();
  std::size_t bad = n;
  if (type[0] == type[1] && type[1] == type[2]) {
    switch (type[0]) {
      case PlyType::kInt8:
        bad = load_positions<std::int8_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kUint8:
        bad = load_positions<std::uint8_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kInt16:
        bad = load_positions<std::int16_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kUint16:
        bad = load_positions<std::uint16_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kInt32:
        bad = load_positions<std::int32_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kUint32:
        bad = load_positions<std::uint32_t, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kFloat32:
        bad = load_positions<float, Swap>(data, stride, at, dst, n);
        break;
      case PlyType::kFloat64:
        bad = load_positions<double, Swap>(data, stride, at, dst, n);
        break;
    }
  } else {
    for (std::size_t i = 0; i < n && bad == n; ++i) {
      const std::byte* rec = data + i * stride;
      for (std::size_t k = 0; k < 3; ++k) {
        const double v = load_real<Swap>(rec + at[k], type[k]);
        if (!std::isfinite(v)) {
          bad = i;
          break;
        }
        dst[i][static_cast<Eigen::Index>(k)] = v;
      }
    }
  }
  if (bad != n) {
    const std::byte* rec = data + bad * stride;
    std::size_t k = 0;
    while (k < 2 && std::isfinite(load_real<Swap>(rec + at[k], type[k]))) ++k;
    src.fail_at(rec + at[k], "non-finite coordinate in vertex " + std::to_string(bad));
  }
  src.skip_records(n, stride);
}

/// A face element whose only property is the index list, with count type C and index type I.
template <class C, class I, bool Swap>
void read_faces_fast(BinarySource<Swap>& src, const PlyElement& e, std::uint32_t nv, TriangleSoup& soup,
                     ReadReport& report) {
  auto& triangles = soup.triangles;
  reserve_bulk(triangles, triangles.size() + static_cast<std::size_t>(std::min<std::uint64_t>(
                                                 e.count, src.remaining() / (sizeof(C) + 3 * sizeof(I)))));
  const std::byte* p = src.cursor();
  const std::byte* const end = src.end();
  auto check = [&](I idx, const std::byte* at, std::uint64_t f) {
    if (static_cast<std::int64_t>(idx) < 0 || static_cast<std::uint64_t>(idx) >= nv)
      src.fail_at(at, "face " + std::to_string(f) + ": index " + std::to_string(static_cast<std::int64_t>(idx)) +
                          " out of range (file has " + std::to_string(nv) + " vertices)");
    return static_cast<std::uint32_t>(idx);
  };
  for (std::uint64_t f = 0; f < e.count; ++f) {
    if (static_cast<std::size_t>(end - p) < sizeof(C)) {
      src.eof_at(p);
    }
    const C count = load<C, Swap>(p);
    if (static_cast<std::int64_t>(count) < 0)
      src.fail_at(p, "negative list length " + std::to_string(static_cast<std::int64_t>(count)) + " in face " +
                         std::to_string(f));
    p += sizeof(C);
    const auto n = static_cast<std::size_t>(count);
    if (static_cast<std::size_t>(end - p) / sizeof(I) < n) {
      src.eof_at(p);
    }
    if (n == 3) {
      const std::uint32_t a = check(load<I, Swap>(p), p, f);
      const std::uint32_t b = check(load<I, Swap>(p + sizeof(I)), p + sizeof(I), f);
      const std::uint32_t c = check(load<I, Swap>(p + 2 * sizeof(I)), p + 2 * sizeof(I), f);
      triangles.push_back({a, b, c});
    } else {
      FanBuilder fan;
      for (std::size_t k = 0; k < n; ++k)
        fan.add(check(load<I, Swap>(p + k * sizeof(I)), p + k * sizeof(I), f), triangles);
      fan.finish(report);
    }
    p += n * sizeof(I);
  }
  src.advance_to(p);
}

template <bool Swap>
bool try_read_faces_fast(BinarySource<Swap>& src, const PlyElement& e, std::uint32_t nv, TriangleSoup& soup,
                         ReadReport& report) {
  if (e.properties.size() != 1) return false;
  const PlyProperty& lp = e.properties[0];
  const PlyType c = lp.count_type, i = lp.type;
  if (i != PlyType::kInt32 && i != PlyType::kUint32) return false;
  const bool signed_index = i == PlyType::kInt32;
  switch (c) {
    case PlyType::kUint8:
      signed_index ? read_faces_fast<std::uint8_t, std::int32_t, Swap>(src, e, nv, soup, report)
                   : read_faces_fast<std::uint8_t, std::uint32_t, Swap>(src, e, nv, soup, report);
      return true;
    case PlyType::kInt32:
      signed_index ? read_faces_fast<std::int32_t, std::int32_t, Swap>(src, e, nv, soup, report)
                   : read_faces_fast<std::int32_t, std::uint32_t, Swap>(src, e, nv, soup, report);
      return true;
    case PlyType::kUint32:
      signed_index ? read_faces_fast<std::uint32_t, std::int32_t, Swap>(src, e, nv, soup, report)
                   : read_faces_fast<std::uint32_t, std::uint32_t, Swap>(src, e, nv, soup, report);
      return true;
    default:
      return false;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Driver

enum class Role { kSkip, kVertex, kFace, kStrips, kEdges };

struct ElementPlan {
  Role role = Role::kSkip;
  std::array<int, 3> xyz{};   // kVertex
  std::size_t list = 0;       // kFace, kStrips: the index list property
  std::array<int, 2> ends{};  // kEdges: the vertex1 and vertex2 properties
};

std::vector<ElementPlan> plan_elements(const PlyHeader& header, std::string_view name, ReadReport& report,
                                       std::uint32_t& num_vertices) {
  std::vector<ElementPlan> plans(header.elements.size());
  bool have_vertices = false;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    ElementPlan& plan = plans[i];
    auto fail = [&](const std::string& message) { throw_at_line(name, e.line, message); };
    if (e.name == "vertex" && !have_vertices) {
      have_vertices = true;
      plan.role = Role::kVertex;
      std::string skipped;
      for (int k = 0; k < 3; ++k) {
        const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
        const int j = e.find(axis);
        if (j < 0) fail(std::string("element 'vertex' has no property '") + axis + "'");
        if (e.properties[static_cast<std::size_t>(j)].is_list)
          fail(std::string("vertex property '") + axis + "' is a list");
        plan.xyz[static_cast<std::size_t>(k)] = j;
      }
      for (std::size_t j = 0; j < e.properties.size(); ++j) {
        if (std::find(plan.xyz.begin(), plan.xyz.end(), static_cast<int>(j)) != plan.xyz.end()) continue;
        skipped += (skipped.empty() ? "" : ", ") + e.properties[j].name;
      }
      if (!skipped.empty()) report.notes.push_back("skipped vertex properties: " + skipped);
      if (e.count >= kInvalidIndex) fail("too many vertices (" + std::to_string(e.count) + ")");
      num_vertices = static_cast<std::uint32_t>(e.count);
      continue;
    }
    if (e.name == "face" || e.name == "tristrips") {
      int j = e.find("vertex_indices");
      if (j < 0) j = e.find("vertex_index");
      if (j >= 0) {
        const PlyProperty& p = e.properties[static_cast<std::size_t>(j)];
        if (!p.is_list) fail("property '" + p.name + "' of element '" + e.name + "' is not a list");
        if (!is_integer(p.type)) fail("property '" + p.name + "' of element '" + e.name + "' has a non-integer type");
        plan.role = e.name == "face" ? Role::kFace : Role::kStrips;
        plan.list = static_cast<std::size_t>(j);
        if (e.properties.size() > 1)
          report.notes.push_back("skipped " + std::to_string(e.properties.size() - 1) + " other propert" +
                                 (e.properties.size() == 2 ? "y" : "ies") + " of element '" + e.name + "'");
        continue;
      }
    }
    if (e.name == "edge") {
      const int a = e.find("vertex1"), b = e.find("vertex2");
      if (a >= 0 && b >= 0) {
        for (const int j : {a, b}) {
          const PlyProperty& p = e.properties[static_cast<std::size_t>(j)];
          if (p.is_list || !is_integer(p.type))
            fail("property '" + p.name + "' of element 'edge' must be a single integer");
        }
        plan.role = Role::kEdges;
        plan.ends = {a, b};
        continue;
      }
    }
    report.notes.push_back("skipped element '" + e.name + "' (" + std::to_string(e.count) + " records)");
  }
  if (!have_vertices) throw_io(name, "the header declares no 'vertex' element");
  return plans;
}

template <class Source>
void read_body(Source& src, const PlyHeader& header, const std::vector<ElementPlan>& plans, std::uint32_t nv,
               ReadResult& result) {
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    const ElementPlan& plan = plans[i];
    src.begin_element(e);
    switch (plan.role) {
      case Role::kSkip:
        skip_element(src, e);
        break;
      case Role::kVertex:
        if constexpr (Source::kBinary) {
          if (e.fixed_size()) {
            read_vertices_fixed(src, e, plan.xyz, result.soup.positions);
            break;
          }
        }
        read_vertices(src, e, plan.xyz, result.soup.positions);
        break;
      case Role::kFace:
        if constexpr (Source::kBinary) {
          if (try_read_faces_fast(src, e, nv, result.soup, result.report)) break;
        }
        read_faces(src, e, plan.list, nv, result.soup, result.report);
        break;
      case Role::kStrips:
        read_strips(src, e, plan.list, nv, result.soup, result.report);
        break;
      case Role::kEdges:
        read_edges(src, e, plan.ends, nv, result.feature_edges);
        break;
    }
  }
}

}  // namespace

ReadResult read_ply(std::span<const std::byte> data, std::string_view name) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  const PlyHeader header = parse_header(text, name);
  ReadResult result;
  result.report.format = MeshFormat::kPly;
  std::uint32_t nv = 0;
  const std::vector<ElementPlan> plans = plan_elements(header, name, result.report, nv);
  constexpr bool kLittleHost = std::endian::native == std::endian::little;
  switch (header.encoding) {
    case Encoding::kAscii: {
      result.report.encoding = "ascii";
      AsciiSource src(text.substr(header.data_offset), header.data_line, name);
      read_body(src, header, plans, nv, result);
      if (!src.at_end())
        result.report.notes.push_back("ignored data after the last element (line " + std::to_string(src.line()) + ")");
      break;
    }
    case Encoding::kBinaryLittle:
    case Encoding::kBinaryBig: {
      const bool little = header.encoding == Encoding::kBinaryLittle;
      result.report.encoding = little ? "binary_little_endian" : "binary_big_endian";
      auto run = [&](auto& src) {
        read_body(src, header, plans, nv, result);
        if (src.remaining() > 0)
          result.report.notes.push_back("ignored " + std::to_string(src.remaining()) + " bytes after the last element");
      };
      if (little == kLittleHost) {
        BinarySource<false> src(data, header.data_offset, name);
        run(src);
      } else {
        BinarySource<true> src(data, header.data_offset, name);
        run(src);
      }
      break;
    }
  }
  return result;
}

// ---------------------------------------------------------------------------------------------------------
// Writer

namespace {

float to_float(const AtomicOutputFile& out, double v, std::size_t vertex) {
  const auto f = static_cast<float>(v);
  if (!std::isfinite(f)) out.fail("vertex " + std::to_string(vertex) + " has a coordinate outside the float range");
  return f;
}

}  // namespace

void write_ply(AtomicOutputFile& out, const FaceView& mesh, const WriteOptions& options) {
  const auto positions = mesh.positions();
  const std::size_t nv = positions.size();
  const std::size_t nf = mesh.num_faces();
  const bool binary = options.binary;
  const auto& props = options.vertex_properties;
  const bool big_faces = mesh.max_face_size() > 255;
  const bool unsigned_index = nv > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());

  std::string header = "ply\nformat ";
  header += binary ? "binary_little_endian" : "ascii";
  header += " 1.0\ncomment written by evenmesh\nelement vertex " + std::to_string(nv) +
            (options.double_precision ? "\nproperty double x\nproperty double y\nproperty double z\n"
                                      : "\nproperty float x\nproperty float y\nproperty float z\n");
  for (const VertexScalarProperty& p : props) header += "property float " + p.name + "\n";
  header += "element face " + std::to_string(nf) + "\nproperty list " + (big_faces ? "uint" : "uchar") + " " +
            (unsigned_index ? "uint" : "int") + " vertex_indices\n";
  if (!options.edges.empty()) {
    const char* type = unsigned_index ? "uint" : "int";
    header += "element edge " + std::to_string(options.edges.size()) + "\nproperty " + type + " vertex1\nproperty " +
              type + " vertex2\n";
  }
  header += "end_header\n";
  out.write(header);

  for (std::size_t v = 0; v < nv; ++v) {
    check_position(out, positions[v], v);
    char* begin = out.reserve(3 * 32 + 1);
    char* q = begin;
    for (int k = 0; k < 3; ++k) {
      if (options.double_precision) {
        const double c = positions[v][k];
        if (binary) {
          q = store_le(q, c);
        } else {
          if (k > 0) *q++ = ' ';
          q = append_double(q, c);
        }
        continue;
      }
      const float c = to_float(out, positions[v][k], v);
      if (binary) {
        q = store_le(q, c);
      } else {
        if (k > 0) *q++ = ' ';
        q = append_float(q, c);
      }
    }
    out.advance(static_cast<std::size_t>(q - begin));
    for (const VertexScalarProperty& p : props) {
      begin = out.reserve(33);
      q = begin;
      if (binary) {
        q = store_le(q, p.values[v]);
      } else {
        *q++ = ' ';
        q = append_float(q, p.values[v]);
      }
      out.advance(static_cast<std::size_t>(q - begin));
    }
    if (!binary) {
      q = out.reserve(1);
      *q = '\n';
      out.advance(1);
    }
  }

  for (std::size_t f = 0; f < nf; ++f) {
    const auto face = mesh.face(f);
    check_face(out, face, f, nv);
    char* begin = out.reserve(32);
    char* q = begin;
    if (binary) {
      q = big_faces ? store_le(q, static_cast<std::uint32_t>(face.size()))
                    : store_le(q, static_cast<std::uint8_t>(face.size()));
    } else {
      q = append_uint(q, face.size());
    }
    out.advance(static_cast<std::size_t>(q - begin));
    for (const std::uint32_t i : face) {
      begin = out.reserve(32);
      q = begin;
      if (binary) {
        q = store_le(q, i);  // int and uint have the same bytes for indices below 2^31
      } else {
        *q++ = ' ';
        q = append_uint(q, i);
      }
      out.advance(static_cast<std::size_t>(q - begin));
    }
    if (!binary) {
      q = out.reserve(1);
      *q = '\n';
      out.advance(1);
    }
  }

  for (const auto& [a, b] : options.edges) {
    char* const begin = out.reserve(72);
    char* q = begin;
    if (binary) {
      q = store_le(q, a);
      q = store_le(q, b);
    } else {
      q = append_uint(q, a);
      *q++ = ' ';
      q = append_uint(q, b);
      *q++ = '\n';
    }
    out.advance(static_cast<std::size_t>(q - begin));
  }
}

}  // namespace evenmesh::detail

// ---------------------------------------------------------------------------------------------------------
// Reading by parts (engine/io/ply_ranges.h)

namespace evenmesh {
namespace {

std::string path_name(const std::filesystem::path& path) { return path.string(); }

/// Reads [offset, offset + size) of the file; IoError when it is shorter.
std::vector<std::byte> read_bytes(const std::filesystem::path& path, std::uint64_t offset, std::uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::throw_io(path_name(path), "cannot open the file");
  std::vector<std::byte> out(size);
  in.seekg(std::streamoff(offset));
  in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size));
  if (std::uint64_t(in.gcount()) != size)
    detail::throw_io(path_name(path), "the file ends before byte " + std::to_string(offset + size) +
                                          ", where its header says its data goes");
  return out;
}

std::int64_t load_count(const std::byte* p, std::uint32_t size, bool is_signed) {
  switch (size) {
    case 1:
      return is_signed ? std::int64_t(std::int8_t(p[0])) : std::int64_t(std::uint8_t(p[0]));
    case 2: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return is_signed ? std::int64_t(std::int16_t(v)) : std::int64_t(v);
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return is_signed ? std::int64_t(std::int32_t(v)) : std::int64_t(v);
    }
  }
}

}  // namespace

std::optional<PlyRanges> ply_ranges(const std::filesystem::path& path) {
  // The header: up to its end_header line, read in growing pieces (at most 1 MiB).
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::throw_io(path_name(path), "cannot open the file");
  std::string text;
  for (std::size_t want = 4096;; want *= 2) {
    text.resize(want);
    in.seekg(0);
    in.read(text.data(), std::streamsize(want));
    text.resize(std::size_t(in.gcount()));
    if (text.find("end_header") != std::string::npos || text.size() < want || want >= (std::size_t(1) << 20)) break;
    in.clear();
  }
  const std::size_t end = text.find("end_header");
  if (end == std::string::npos) return std::nullopt;
  const std::size_t eol = text.find('\n', end);
  if (eol == std::string::npos) return std::nullopt;
  const detail::PlyHeader header = detail::parse_header(std::string_view(text).substr(0, eol + 1), path_name(path));
  if (header.encoding != detail::Encoding::kBinaryLittle || std::endian::native != std::endian::little)
    return std::nullopt;
  PlyRanges r;
  std::uint64_t offset = header.data_offset;
  bool have_vertices = false;
  for (const detail::PlyElement& e : header.elements) {
    if (e.name == "face") {
      if (!have_vertices) return std::nullopt;
      int list = -1;
      std::uint32_t at = 0, before = 0;
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const detail::PlyProperty& p = e.properties[i];
        if (p.is_list) {
          if (list >= 0 || (p.name != "vertex_indices" && p.name != "vertex_index")) return std::nullopt;
          if (detail::type_size(p.type) != 4 || !detail::is_integer(p.type)) return std::nullopt;
          list = int(i);
          before = at;
          at += std::uint32_t(detail::type_size(p.count_type)) + 12;
          r.count_size = std::uint32_t(detail::type_size(p.count_type));
          r.count_signed = p.count_type == detail::PlyType::kInt8 || p.count_type == detail::PlyType::kInt16 ||
                           p.count_type == detail::PlyType::kInt32;
          r.index_signed = p.type == detail::PlyType::kInt32;
        } else {
          at += std::uint32_t(detail::type_size(p.type));
        }
      }
      if (list < 0) return std::nullopt;
      r.faces = e.count;
      r.face_offset = offset;
      r.face_stride = at;
      r.count_at = before;
      return r;
    }
    if (!e.fixed_size()) return std::nullopt;
    if (e.name == "vertex") {
      std::uint32_t at = 0;
      int found = 0;
      for (const detail::PlyProperty& p : e.properties) {
        for (int c = 0; c < 3; ++c)
          if (p.name == std::string_view("xyz" + c, 1)) {
            if (p.type != detail::PlyType::kFloat32 && p.type != detail::PlyType::kFloat64) return std::nullopt;
            r.xyz_at[std::size_t(c)] = at;
            r.xyz_double[std::size_t(c)] = p.type == detail::PlyType::kFloat64;
            ++found;
          }
        at += std::uint32_t(detail::type_size(p.type));
      }
      if (found != 3) return std::nullopt;
      r.vertices = e.count;
      r.vertex_offset = offset;
      r.vertex_stride = at;
      have_vertices = true;
    }
    offset += e.count * e.min_binary_size();
  }
  return std::nullopt;
}

std::vector<Triangle> read_ply_faces(const std::filesystem::path& path, const PlyRanges& layout,
                                     std::uint64_t first, std::uint64_t count) {
  if (first + count > layout.faces) detail::throw_io(path_name(path), "asked for faces past the last one");
  std::vector<Triangle> out(count);
  constexpr std::uint64_t kBlock = 1 << 16;  // faces per read
  for (std::uint64_t done = 0; done < count; done += kBlock) {
    const std::uint64_t n = std::min(kBlock, count - done);
    const std::vector<std::byte> bytes =
        read_bytes(path, layout.face_offset + (first + done) * layout.face_stride, n * layout.face_stride);
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::byte* rec = bytes.data() + k * layout.face_stride + layout.count_at;
      const std::uint64_t f = first + done + k;
      const std::int64_t corners = load_count(rec, layout.count_size, layout.count_signed);
      if (corners != 3)
        detail::throw_io(path_name(path), "face " + std::to_string(f) + " has " + std::to_string(corners) +
                                              " corners: a PLY is read by parts only when every face is a "
                                              "triangle (triangulate it first: evenmesh convert)");
      for (int c = 0; c < 3; ++c) {
        const std::int64_t v = load_count(rec + layout.count_size + 4 * c, 4, layout.index_signed);
        if (v < 0 || std::uint64_t(v) >= layout.vertices)
          detail::throw_io(path_name(path), "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                                                " but the file has " + std::to_string(layout.vertices) + " vertices");
        out[done + k][std::size_t(c)] = std::uint32_t(v);
      }
    }
  }
  return out;
}

std::vector<Vec3> read_ply_vertices(const std::filesystem::path& path, const PlyRanges& layout,
                                    std::span<const std::uint32_t> ids) {
  std::vector<Vec3> out(ids.size());
  // Runs of ids whose records lie close together (gaps under 4,096 records) are read at once.
  constexpr std::uint64_t kGap = 4096, kMaxRun = 1 << 18;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i + 1;
    while (j < ids.size() && ids[j] - ids[j - 1] < kGap && ids[j] - ids[i] < kMaxRun) ++j;
    if (ids[j - 1] >= layout.vertices) detail::throw_io(path_name(path), "asked for a vertex past the last one");
    const std::vector<std::byte> bytes = read_bytes(path, layout.vertex_offset + ids[i] * layout.vertex_stride,
                                                    (std::uint64_t(ids[j - 1] - ids[i]) + 1) * layout.vertex_stride);
    for (std::size_t k = i; k < j; ++k) {
      const std::byte* rec = bytes.data() + std::uint64_t(ids[k] - ids[i]) * layout.vertex_stride;
      for (int c = 0; c < 3; ++c) {
        const std::byte* p = rec + layout.xyz_at[std::size_t(c)];
        double v;
        if (layout.xyz_double[std::size_t(c)]) {
          std::memcpy(&v, p, 8);
        } else {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
        }
        if (!std::isfinite(v))
          detail::throw_io(path_name(path), "vertex " + std::to_string(ids[k]) + " has a coordinate that is not finite");
        out[k][c] = v;
      }
    }
    i = j;
  }
  return out;
}

}  // namespace evenmesh
