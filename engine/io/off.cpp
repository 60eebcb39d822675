// Object File Format (OFF and its COFF/NOFF/CNOFF/STOFF variants), ASCII only. Read line by line: one vertex
// or face per line, so that the per-vertex and per-face extras (colours, normals) can be skipped.

#include "engine/io/io_internal.h"
#include "engine/io/text_scanner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace evenmesh::detail {
namespace {

class OffReader {
 public:
  OffReader(std::string_view text, std::string_view name) : text_(text), name_(name), lines_(text) {
    result_.report.format = MeshFormat::kOff;
    result_.report.encoding = "ascii";
  }

  ReadResult read() {
    std::string_view line;
    if (!next_content(line)) throw_io(name_, "empty file (expected an 'OFF' header)");
    Tokens header(line);
    std::string_view kw;
    header.next(kw);
    check_header_keyword(kw);
    std::string_view counts_line = header.rest();
    if (counts_line.starts_with("BINARY")) fail("binary OFF is not supported");
    if (counts_line.empty()) {
      if (!next_content(counts_line)) fail("unexpected end of file: expected the vertex and face counts");
    }
    std::uint64_t nv = 0, nf = 0;
    read_counts(counts_line, nv, nf);

    auto& soup = result_.soup;
    // Reserve no more than the text can hold, so that a corrupt count cannot trigger a huge allocation.
    reserve_bulk(soup.positions, static_cast<std::size_t>(std::min<std::uint64_t>(nv, text_.size() / 6)));
    reserve_bulk(soup.triangles, static_cast<std::size_t>(std::min<std::uint64_t>(nf, text_.size() / 8)));
    for (std::uint64_t v = 0; v < nv; ++v) {
      if (!next_content(line))
        fail("unexpected end of file: found " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
      read_vertex(line);
    }
    for (std::uint64_t f = 0; f < nf; ++f) {
      if (!next_content(line))
        fail("unexpected end of file: found " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
      read_face(line, nv);
    }
    if (next_content(line)) fail("unexpected data after the last of the " + std::to_string(nf) + " declared faces");
    return std::move(result_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw_at_line(name_, lines_.line_number(), message); }

  /// The next line with something other than blanks and a comment, comment removed.
  bool next_content(std::string_view& line) {
    while (lines_.next(line)) {
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      for (const char c : line)
        if (!is_blank(c)) return true;
    }
    return false;
  }

  void check_header_keyword(std::string_view kw) {
    // [ST][C][N][4][n]OFF; the 4D and n-dimensional variants are not meshes we can use.
    if (kw.size() < 3 || !kw.ends_with("OFF"))
      fail("expected an OFF header ('OFF', 'COFF', 'NOFF', ...), found " + quote_token(kw));
    const std::string_view prefix = kw.substr(0, kw.size() - 3);
    std::size_t i = 0;
    if (prefix.substr(i).starts_with("ST")) i += 2;
    if (i < prefix.size() && prefix[i] == 'C') ++i;
    if (i < prefix.size() && prefix[i] == 'N') ++i;
    if (i < prefix.size() && (prefix[i] == '4' || prefix[i] == 'n'))
      fail("unsupported OFF variant " + quote_token(kw) + " (only 3D meshes are read)");
    if (i != prefix.size()) fail("expected an OFF header ('OFF', 'COFF', 'NOFF', ...), found " + quote_token(kw));
  }

  std::uint64_t read_count(Tokens& tokens, const char* what) {
    std::string_view t;
    if (!tokens.next(t)) fail(std::string("expected the ") + what + " count");
    std::int64_t n;
    if (!parse_int64(t, n) || n < 0) fail(std::string("invalid ") + what + " count " + quote_token(t));
    return static_cast<std::uint64_t>(n);
  }

  void read_counts(std::string_view line, std::uint64_t& nv, std::uint64_t& nf) {
    Tokens tokens(line);
    nv = read_count(tokens, "vertex");
    nf = read_count(tokens, "face");
    std::string_view t;
    if (tokens.next(t)) {  // the edge count, unused
      std::int64_t ne;
      if (!parse_int64(t, ne) || ne < 0) fail("invalid edge count " + quote_token(t));
      if (tokens.next(t)) fail("unexpected " + quote_token(t) + " after the counts");
    }
    if (nv >= kInvalidIndex) fail("too many vertices (" + std::to_string(nv) + ")");
  }

  void read_vertex(std::string_view line) {
    Tokens tokens(line);
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      std::string_view t;
      if (!tokens.next(t)) fail("expected 3 vertex coordinates");
      double v;
      if (!parse_double(t, v)) fail("invalid coordinate " + quote_token(t));
      if (!std::isfinite(v)) fail("non-finite coordinate " + quote_token(t));
      p[k] = v;
    }
    // Colours (COFF), normals (NOFF) or texture coordinates (STOFF) may follow: ignored.
    result_.soup.positions.push_back(p);
  }

  void read_face(std::string_view line, std::uint64_t nv) {
    Tokens tokens(line);
    std::string_view t;
    tokens.next(t);
    std::int64_t n;
    if (!parse_int64(t, n) || n < 0) fail("invalid face corner count " + quote_token(t));
    auto& report = result_.report;
    std::uint32_t first = 0, previous = 0;
    for (std::int64_t k = 0; k < n; ++k) {
      if (!tokens.next(t))
        fail("face has " + std::to_string(n) + " corners but only " + std::to_string(k) + " indices");
      std::int64_t idx;
      if (!parse_int64(t, idx)) fail("invalid vertex index " + quote_token(t));
      if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv)
        fail("face index " + std::to_string(idx) + " out of range (file has " + std::to_string(nv) + " vertices)");
      const auto c = static_cast<std::uint32_t>(idx);
      if (k == 0) {
        first = c;
      } else if (k >= 2) {
        result_.soup.triangles.push_back({first, previous, c});
      }
      previous = c;
    }
    // Face colour values may follow: ignored.
    if (n < 3) {
      ++report.faces_dropped_too_small;
    } else if (n > 3) {
      ++report.polygons_triangulated;
      report.triangles_from_polygons += static_cast<std::size_t>(n) - 2;
    }
  }

  std::string_view text_;
  std::string_view name_;
  LineReader lines_;
  ReadResult result_;
};

}  // namespace

ReadResult read_off(std::string_view text, std::string_view name) { return OffReader(text, name).read(); }

void write_off(AtomicOutputFile& out, const FaceView& mesh) {
  const auto positions = mesh.positions();
  {
    char* const begin = out.reserve(80);
    char* q = begin;
    for (const char c : std::string_view("OFF\n")) *q++ = c;
    q = append_uint(q, positions.size());
    *q++ = ' ';
    q = append_uint(q, mesh.num_faces());
    for (const char c : std::string_view(" 0\n")) *q++ = c;
    out.advance(static_cast<std::size_t>(q - begin));
  }
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3& p = positions[v];
    check_position(out, p, v);
    char* const begin = out.reserve(128);
    char* q = begin;
    for (int k = 0; k < 3; ++k) {
      if (k > 0) *q++ = ' ';
      q = append_double(q, p[k]);
    }
    *q++ = '\n';
    out.advance(static_cast<std::size_t>(q - begin));
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto face = mesh.face(f);
    check_face(out, face, f, positions.size());
    char* begin = out.reserve(32);
    char* q = append_uint(begin, face.size());
    out.advance(static_cast<std::size_t>(q - begin));
    for (const std::uint32_t i : face) {
      begin = out.reserve(32);
      q = begin;
      *q++ = ' ';
      q = append_uint(q, i);
      out.advance(static_cast<std::size_t>(q - begin));
    }
    q = out.reserve(1);
    *q = '\n';
    out.advance(1);
  }
}

}  // namespace evenmesh::detail
