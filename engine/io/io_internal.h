#pragma once
// Internal interface between the io dispatcher (mesh_io.cpp) and the per-format readers and writers.

#include "engine/core/huge_pages.h"
#include "engine/io/atomic_file.h"
#include "engine/io/mesh_io.h"

#include <bit>
#include <cstddef>
#include <cstring>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace evenmesh::detail {

// Readers. `name` only appears in error messages. They return indices in range and finite positions.
ReadResult read_obj(std::string_view text, std::string_view name);
ReadResult read_off(std::string_view text, std::string_view name);
ReadResult read_ply(std::span<const std::byte> data, std::string_view name);
ReadResult read_stl(std::span<const std::byte> data, std::string_view name);

/// A read-only view of a triangle or a polygon soup, so that each writer exists once.
/// The polygon offsets must have been validated (see validate_polygon_offsets) before use.
class FaceView {
 public:
  explicit FaceView(const TriangleSoup& soup) : positions_(soup.positions), triangles_(soup.triangles) {}
  FaceView(std::span<const Vec3> positions, std::span<const Triangle> triangles)
      : positions_(positions), triangles_(triangles) {}
  explicit FaceView(const PolygonSoup& soup)
      : positions_(soup.positions), indices_(soup.indices), offsets_(soup.offsets), polygons_(true) {}

  [[nodiscard]] std::span<const Vec3> positions() const { return positions_; }
  [[nodiscard]] std::size_t num_faces() const { return polygons_ ? offsets_.size() - 1 : triangles_.size(); }
  [[nodiscard]] std::span<const std::uint32_t> face(std::size_t f) const {
    if (!polygons_) return std::span<const std::uint32_t>(triangles_[f].data(), 3);
    return std::span<const std::uint32_t>(indices_.data() + offsets_[f], offsets_[f + 1] - offsets_[f]);
  }
  [[nodiscard]] std::size_t max_face_size() const;
  /// Triangles a fan triangulation of every face gives (faces with fewer than 3 corners give none).
  [[nodiscard]] std::size_t num_fan_triangles() const;

 private:
  std::span<const Vec3> positions_;
  std::span<const Triangle> triangles_;
  std::span<const std::uint32_t> indices_;
  std::span<const std::uint32_t> offsets_;
  bool polygons_ = false;
};

/// Throws IoError through `out` if a corner of face f is not a vertex index.
inline void check_face(const AtomicOutputFile& out, std::span<const std::uint32_t> face, std::size_t f,
                       std::size_t num_vertices) {
  for (const std::uint32_t i : face)
    if (i >= num_vertices)
      out.fail("face " + std::to_string(f) + " uses vertex " + std::to_string(i) + " but the mesh has " +
               std::to_string(num_vertices) + " vertices");
}
/// Throws IoError through `out` if vertex v has a NaN or infinite coordinate.
void check_position(const AtomicOutputFile& out, const Vec3& p, std::size_t v);

// Writers: they stream into `out` and validate indices and positions as they go; the caller commits.
/// `edges` (in range, checked by the caller) are written as `l` lines after the faces.
void write_obj(AtomicOutputFile& out, const FaceView& mesh, std::span<const std::array<std::uint32_t, 2>> edges = {});
void write_off(AtomicOutputFile& out, const FaceView& mesh);
void write_ply(AtomicOutputFile& out, const FaceView& mesh, const WriteOptions& options);
void write_stl(AtomicOutputFile& out, const FaceView& mesh, bool binary);

/// v.reserve(n), then advise_huge_pages on the new buffer. For the bulk outputs of readers.
template <class T>
void reserve_bulk(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// Appends the shortest round-trip text of v (std::to_chars) at p; returns the end. Needs 32 bytes.
char* append_double(char* p, double v);
char* append_float(char* p, float v);
char* append_uint(char* p, std::uint64_t v);

/// Stores value at p in little-endian byte order; returns p + sizeof value.
template <class T>
char* store_le(char* p, T value) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(p, &value, sizeof value);
  } else {
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    for (std::size_t i = 0; i < sizeof value; ++i) p[i] = bytes[sizeof value - 1 - i];
  }
  return p + sizeof value;
}

}  // namespace evenmesh::detail
