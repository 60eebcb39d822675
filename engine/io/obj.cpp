// Wavefront OBJ: only `v` and `f` matter; every other statement is ignored.

#include "engine/io/io_internal.h"
#include "engine/io/text_scanner.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace evenmesh::detail {
namespace {

bool is_keyword(std::string_view token) {
  for (const char c : token)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool ignored_statement(std::string_view kw) {
  static constexpr std::array<std::string_view, 9> kIgnored = {"vn", "vt",     "vp",     "o", "g",
                                                               "s",  "usemtl", "mtllib", "p"};
  for (const std::string_view k : kIgnored)
    if (kw == k) return true;
  return false;
}

/// The texture or normal part of a face corner: empty or an integer (we do not use it).
bool valid_secondary_index(std::string_view part) {
  std::int64_t unused;
  return part.empty() || parse_int64(part, unused);
}

class ObjReader {
 public:
  ObjReader(std::string_view text, std::string_view name) : text_(text), name_(name) {
    result_.report.format = MeshFormat::kObj;
    result_.report.encoding = "ascii";
  }

  ReadResult read() {
    LineReader lines(text_);
    std::string_view line;
    while (lines.next(line)) {
      line_ = lines.line_number();
      Tokens tokens(line);
      std::string_view kw;
      if (!tokens.next(kw) || kw.front() == '#') continue;
      if (kw == "v") {
        read_vertex(tokens);
      } else if (kw == "f") {
        read_face(tokens);
      } else if (kw == "l") {
        read_line(tokens);
      } else if (ignored_statement(kw)) {
        continue;
      } else if (is_keyword(kw)) {
        if (unknown_count_++ == 0) {
          first_unknown_ = std::string(kw);
          first_unknown_line_ = line_;
        }
      } else {
        fail("unexpected " + quote_token(kw) + " at the start of a line");
      }
    }
    const std::size_t nv = result_.soup.positions.size();
    // Positive indices are checked here rather than per face, so that a face may refer to a vertex
    // defined further down, as some writers do.
    if (max_index_ > nv)
      throw_at_line(
          name_, max_index_line_,
          "face index " + std::to_string(max_index_) + " out of range (file has " + std::to_string(nv) + " vertices)");
    if (unknown_count_ > 0)
      result_.report.notes.push_back("ignored " + std::to_string(unknown_count_) +
                                     " line(s) with unsupported statements (first: '" + first_unknown_ + "' on line " +
                                     std::to_string(first_unknown_line_) + ")");
    return std::move(result_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw_at_line(name_, line_, message); }

  void read_vertex(Tokens& tokens) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      std::string_view t;
      if (!tokens.next(t) || t.front() == '#') fail("expected 3 coordinates after 'v'");
      double v;
      if (!parse_double(t, v)) fail("invalid coordinate " + quote_token(t));
      if (!std::isfinite(v)) fail("non-finite coordinate " + quote_token(t));
      p[k] = v;
    }
    // A fourth value (w) or vertex colours may follow: ignored.
    result_.soup.positions.push_back(p);
  }

  std::uint32_t corner(std::string_view t) {
    const std::size_t slash = t.find('/');
    const std::string_view v = t.substr(0, slash);
    std::int64_t idx;
    if (!parse_int64(v, idx)) fail("invalid vertex index " + quote_token(t));
    if (slash != std::string_view::npos) {
      const std::string_view rest = t.substr(slash + 1);
      const std::size_t slash2 = rest.find('/');
      const std::string_view tex = rest.substr(0, slash2);
      const std::string_view normal = slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
      if (!valid_secondary_index(tex) || !valid_secondary_index(normal) || normal.find('/') != std::string_view::npos)
        fail("invalid face corner " + quote_token(t));
    }
    const std::size_t nv = result_.soup.positions.size();
    if (idx > 0) {
      if (static_cast<std::uint64_t>(idx) >= kInvalidIndex) fail("face index " + std::to_string(idx) + " out of range");
      if (static_cast<std::uint64_t>(idx) > max_index_) {
        max_index_ = static_cast<std::uint64_t>(idx);
        max_index_line_ = line_;
      }
      return static_cast<std::uint32_t>(idx - 1);
    }
    if (idx == 0) fail("face index 0 is invalid (OBJ indices start at 1)");
    // Relative index: -1 is the last vertex defined so far.
    if (idx < -static_cast<std::int64_t>(nv))
      fail("relative face index " + std::to_string(idx) + " out of range (" + std::to_string(nv) +
           " vertices defined so far)");
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(nv) + idx);
  }

  void read_face(Tokens& tokens) {
    auto& report = result_.report;
    auto& triangles = result_.soup.triangles;
    std::uint32_t first = 0, previous = 0;
    std::size_t n = 0;
    std::string_view t;
    while (tokens.next(t) && t.front() != '#') {
      const std::uint32_t c = corner(t);
      if (n == 0) {
        first = c;
      } else if (n >= 2) {
        triangles.push_back({first, previous, c});
      }
      previous = c;
      ++n;
    }
    if (n < 3) {
      ++report.faces_dropped_too_small;
    } else if (n > 3) {
      ++report.polygons_triangulated;
      report.triangles_from_polygons += n - 2;
    }
  }

  /// A polyline `l v1 v2 ...` (corners as in faces, a texture index allowed): its segments are feature
  /// edges, marked as such when the mesh is remeshed.
  void read_line(Tokens& tokens) {
    std::uint32_t previous = 0;
    std::size_t n = 0;
    std::string_view t;
    while (tokens.next(t) && t.front() != '#') {
      const std::uint32_t c = corner(t);
      if (n > 0 && c != previous) result_.feature_edges.push_back({previous, c});
      previous = c;
      ++n;
    }
    if (n < 2) fail("a line ('l') needs at least 2 vertices");
  }

  std::string_view text_;
  std::string_view name_;
  ReadResult result_;
  std::size_t line_ = 0;
  std::uint64_t max_index_ = 0;  // largest positive (1-based) index seen
  std::size_t max_index_line_ = 0;
  std::size_t unknown_count_ = 0;
  std::string first_unknown_;
  std::size_t first_unknown_line_ = 0;
};

}  // namespace

ReadResult read_obj(std::string_view text, std::string_view name) { return ObjReader(text, name).read(); }

void write_obj(AtomicOutputFile& out, const FaceView& mesh, std::span<const std::array<std::uint32_t, 2>> edges) {
  const auto positions = mesh.positions();
  out.write("# written by evenmesh\n");
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3& p = positions[v];
    check_position(out, p, v);
    char* const begin = out.reserve(128);
    char* q = begin;
    *q++ = 'v';
    for (int k = 0; k < 3; ++k) {
      *q++ = ' ';
      q = append_double(q, p[k]);
    }
    *q++ = '\n';
    out.advance(static_cast<std::size_t>(q - begin));
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto face = mesh.face(f);
    check_face(out, face, f, positions.size());
    char* q = out.reserve(1);
    *q = 'f';
    out.advance(1);
    for (const std::uint32_t i : face) {
      char* const begin = out.reserve(32);
      q = begin;
      *q++ = ' ';
      q = append_uint(q, std::uint64_t{i} + 1);
      out.advance(static_cast<std::size_t>(q - begin));
    }
    q = out.reserve(1);
    *q = '\n';
    out.advance(1);
  }
  for (const auto& [a, b] : edges) {
    char* const begin = out.reserve(72);
    char* q = begin;
    *q++ = 'l';
    *q++ = ' ';
    q = append_uint(q, std::uint64_t{a} + 1);
    *q++ = ' ';
    q = append_uint(q, std::uint64_t{b} + 1);
    *q++ = '\n';
    out.advance(static_cast<std::size_t>(q - begin));
  }
}

}  // namespace evenmesh::detail
