// STL, binary and ASCII. STL stores three positions per facet and no indices: the reader welds exactly equal
// positions into one vertex so that the soup is indexed like the other formats.

#include "engine/io/io_internal.h"
#include "engine/io/text_scanner.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace evenmesh::detail {
namespace {

constexpr std::size_t kHeaderSize = 80;
constexpr std::size_t kFacetSize = 50;

/// Maps each distinct position to one vertex index (open addressing; -0.0 and 0.0 are the same position).
class PositionWelder {
 public:
  PositionWelder(std::vector<Vec3>& positions, std::size_t expected) : positions_(positions) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected && capacity < (std::size_t{1} << 31)) capacity *= 2;
    reserve_bulk(slots_, capacity);
    slots_.assign(capacity, kInvalidIndex);
  }

  /// The vertex index of p (finite), adding a vertex if p is new.
  std::uint32_t index(const Vec3& p) {
    std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash(p) & mask;; s = (s + 1) & mask) {
      const std::uint32_t v = slots_[s];
      if (v == kInvalidIndex) {
        const auto id = static_cast<std::uint32_t>(positions_.size());
        positions_.push_back(p);
        slots_[s] = id;
        if (2 * positions_.size() > slots_.size()) grow();
        return id;
      }
      if (positions_[v] == p) return v;
    }
  }

 private:
  static std::uint64_t bits(double d) { return d == 0.0 ? 0 : std::bit_cast<std::uint64_t>(d); }
  static std::size_t hash(const Vec3& p) {
    std::uint64_t h = bits(p.x());
    h = (h ^ std::rotl(bits(p.y()), 21)) * 0x9e3779b97f4a7c15ULL;
    h = (h ^ std::rotl(bits(p.z()), 42)) * 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
  void grow() {
    std::vector<std::uint32_t> bigger;
    reserve_bulk(bigger, slots_.size() * 2);
    bigger.assign(slots_.size() * 2, kInvalidIndex);
    const std::size_t mask = bigger.size() - 1;
    for (const std::uint32_t v : slots_) {
      if (v == kInvalidIndex) continue;
      std::size_t s = hash(positions_[v]) & mask;
      while (bigger[s] != kInvalidIndex) s = (s + 1) & mask;
      bigger[s] = v;
    }
    slots_ = std::move(bigger);
  }

  std::vector<Vec3>& positions_;
  std::vector<std::uint32_t> slots_;
};

std::uint32_t load_u32_le(const std::byte* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return u;
}

float load_f32_le(const std::byte* p) { return std::bit_cast<float>(load_u32_le(p)); }

void add_weld_note(ReadResult& r, std::size_t corners) {
  r.report.notes.push_back("welded " + std::to_string(corners) + " facet corners into " +
                           std::to_string(r.soup.positions.size()) + " vertices");
}

ReadResult read_binary(std::span<const std::byte> data, std::uint32_t n, std::string_view name) {
  ReadResult r;
  r.report.format = MeshFormat::kStl;
  r.report.encoding = "binary_little_endian";
  reserve_bulk(r.soup.triangles, n);
  reserve_bulk(r.soup.positions, n / 2 + 3);  // a closed mesh has about half as many vertices as triangles
  PositionWelder weld(r.soup.positions, n / 2 + 3);
  const std::byte* p = data.data() + kHeaderSize + 4;
  for (std::uint32_t f = 0; f < n; ++f, p += kFacetSize) {
    Triangle t;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::byte* q = p + 12 + 12 * k;  // after the normal
      const Vec3 pos(load_f32_le(q), load_f32_le(q + 4), load_f32_le(q + 8));
      if (!pos.allFinite()) {
        const std::size_t c = std::isfinite(pos.x()) ? (std::isfinite(pos.y()) ? 2 : 1) : 0;
        throw_at_byte(name, static_cast<std::size_t>(q - data.data()) + 4 * c,
                      "non-finite coordinate in facet " + std::to_string(f));
      }
      t[k] = weld.index(pos);
    }
    r.soup.triangles.push_back(t);
  }
  add_weld_note(r, std::size_t{3} * n);
  return r;
}

class AsciiStlReader {
 public:
  AsciiStlReader(std::string_view text, std::string_view name)
      : tokens_(text), name_(name), weld_(result_.soup.positions, text.size() / 200 + 16) {
    result_.report.format = MeshFormat::kStl;
    result_.report.encoding = "ascii";
  }

  ReadResult read() {
    expect("solid");
    tokens_.skip_line();  // the solid's name
    std::string_view t;
    for (;;) {
      if (!tokens_.next(t)) {
        result_.report.notes.push_back("missing 'endsolid' at the end of the file");
        break;
      }
      if (iequals(t, "endsolid")) {
        tokens_.skip_line();
        if (tokens_.at_end()) break;
        expect("solid");  // several solids in one file
        tokens_.skip_line();
        continue;
      }
      if (!iequals(t, "facet")) fail("expected 'facet' or 'endsolid', found " + quote_token(t));
      read_facet();
    }
    add_weld_note(result_, corners_total_);
    return std::move(result_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw_at_line(name_, tokens_.token_line(), message); }

  std::string_view next() {
    std::string_view t;
    if (!tokens_.next(t)) fail("unexpected end of file inside a facet");
    return t;
  }
  void expect(std::string_view keyword) {
    std::string_view t;
    if (!tokens_.next(t)) fail("unexpected end of file: expected '" + std::string(keyword) + "'");
    if (!iequals(t, keyword)) fail("expected '" + std::string(keyword) + "', found " + quote_token(t));
  }
  double number(bool must_be_finite) {
    const std::string_view t = next();
    double v;
    if (!parse_double(t, v)) fail("invalid number " + quote_token(t));
    if (must_be_finite && !std::isfinite(v)) fail("non-finite coordinate " + quote_token(t));
    return v;
  }

  void read_facet() {
    expect("normal");
    for (int k = 0; k < 3; ++k) number(false);  // recomputed from the positions by whoever needs it
    expect("outer");
    expect("loop");
    corners_.clear();
    for (;;) {
      const std::string_view t = next();
      if (iequals(t, "endloop")) break;
      if (!iequals(t, "vertex")) fail("expected 'vertex' or 'endloop', found " + quote_token(t));
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = number(true);
      corners_.push_back(weld_.index(p));
    }
    expect("endfacet");
    corners_total_ += corners_.size();
    auto& report = result_.report;
    if (corners_.size() < 3) {
      ++report.faces_dropped_too_small;
      return;
    }
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k)
      result_.soup.triangles.push_back({corners_[0], corners_[k], corners_[k + 1]});
    if (corners_.size() > 3) {
      ++report.polygons_triangulated;
      report.triangles_from_polygons += corners_.size() - 2;
    }
  }

  TokenStream tokens_;
  std::string_view name_;
  ReadResult result_;
  PositionWelder weld_;
  std::vector<std::uint32_t> corners_;
  std::size_t corners_total_ = 0;
};

bool starts_with_solid(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && is_space(text[i])) ++i;
  return text.size() - i >= 5 && iequals(text.substr(i, 5), "solid");
}

}  // namespace

ReadResult read_stl(std::span<const std::byte> data, std::string_view name) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  const bool solid = starts_with_solid(text);
  if (data.size() >= kHeaderSize + 4) {
    const std::uint32_t n = load_u32_le(data.data() + kHeaderSize);
    // Some binary files start with "solid" too: a matching size decides.
    if (data.size() == kHeaderSize + 4 + kFacetSize * std::uint64_t{n}) return read_binary(data, n, name);
    const std::string size_error = "binary STL header announces " + std::to_string(n) + " triangles (" +
                                   std::to_string(kHeaderSize + 4 + kFacetSize * std::uint64_t{n}) +
                                   " bytes) but the file has " + std::to_string(data.size()) + " bytes";
    // Text never contains NUL bytes: a file that does is a damaged binary one, even if it starts with "solid".
    if (!solid || std::memchr(text.data(), 0, text.size()) != nullptr) throw_at_byte(name, kHeaderSize, size_error);
    return AsciiStlReader(text, name).read();
  }
  if (!solid)
    throw_io(name, "too short for a binary STL (" + std::to_string(data.size()) + " bytes) and not ASCII STL");
  return AsciiStlReader(text, name).read();
}

namespace {

char* append_text(char* p, std::string_view s) {
  std::memcpy(p, s.data(), s.size());
  return p + s.size();
}

char* append_vec(char* p, const Vec3& v) {
  for (int k = 0; k < 3; ++k) {
    *p++ = ' ';
    p = append_double(p, v[k]);
  }
  *p++ = '\n';
  return p;
}

}  // namespace

void write_stl(AtomicOutputFile& out, const FaceView& mesh, bool binary) {
  const auto positions = mesh.positions();
  const std::size_t num_triangles = mesh.num_fan_triangles();
  char* q = nullptr;
  if (binary) {
    if (num_triangles > 0xffffffffULL)
      out.fail("too many triangles for binary STL (" + std::to_string(num_triangles) + ")");
    q = out.reserve(kHeaderSize + 4);
    std::memset(q, ' ', kHeaderSize);
    // Not starting with "solid", so that no reader takes the file for ASCII.
    append_text(q, "binary STL written by evenmesh");
    store_le(q + kHeaderSize, static_cast<std::uint32_t>(num_triangles));
    out.advance(kHeaderSize + 4);
  } else {
    out.write("solid evenmesh\n");
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto face = mesh.face(f);
    check_face(out, face, f, positions.size());
    for (const std::uint32_t v : face) check_position(out, positions[v], v);
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      const Vec3& a = positions[face[0]];
      const Vec3& b = positions[face[k]];
      const Vec3& c = positions[face[k + 1]];
      const Vec3 cross = (b - a).cross(c - a);
      const double length = cross.norm();
      const Vec3 normal = length > 0 && std::isfinite(length) ? Vec3(cross / length) : Vec3::Zero();
      if (binary) {
        char* const begin = out.reserve(kFacetSize);
        q = begin;
        for (const Vec3* v : {&normal, &a, &b, &c}) {
          for (int i = 0; i < 3; ++i) {
            const auto x = static_cast<float>((*v)[i]);
            if (!std::isfinite(x)) out.fail("vertex coordinate outside the float range in face " + std::to_string(f));
            q = store_le(q, x);
          }
        }
        q = store_le(q, std::uint16_t{0});
        out.advance(kFacetSize);
      } else {
        char* const begin = out.reserve(512);
        q = append_text(begin, "  facet normal");
        q = append_vec(q, normal);
        q = append_text(q, "    outer loop\n");
        for (const Vec3* v : {&a, &b, &c}) {
          q = append_text(q, "      vertex");
          q = append_vec(q, *v);
        }
        q = append_text(q, "    endloop\n  endfacet\n");
        out.advance(static_cast<std::size_t>(q - begin));
      }
    }
  }
  if (!binary) out.write("endsolid evenmesh\n");
}

}  // namespace evenmesh::detail
