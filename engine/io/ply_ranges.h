#pragma once
// Reading a binary PLY by parts: a range of its faces, and the vertices they use, by file offset. For a
// process that holds only its share of a mesh too large for one (evenmesh-mpi). Only the layout that lets
// every part be found without reading what comes before it: binary little endian, vertices in fixed-size
// records with x, y, z (float or double), and faces in fixed-size records with one list of 3 corner indices
// (32-bit). Everything else is read whole (read_mesh).

#include "engine/core/types.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

namespace evenmesh {

struct PlyRanges {
  std::uint64_t vertices = 0, faces = 0;
  std::uint64_t vertex_offset = 0, vertex_stride = 0;  ///< bytes: the first vertex record, and one record
  std::array<std::uint32_t, 3> xyz_at{};               ///< offsets of x, y, z in a vertex record
  std::array<bool, 3> xyz_double{};                    ///< double (else float)
  std::uint64_t face_offset = 0, face_stride = 0;      ///< as for vertices, for a triangle's record
  std::uint32_t count_at = 0, count_size = 1;          ///< the list's count in a face record, and its bytes
  bool count_signed = false, index_signed = false;
};

/// The layout of the PLY at `path` when it is the one above (faces are only assumed to be triangles here;
/// read_ply_faces checks each); std::nullopt for any other PLY. IoError when the file cannot be read or its
/// header is not PLY.
[[nodiscard]] std::optional<PlyRanges> ply_ranges(const std::filesystem::path& path);

/// Faces [first, first + count). IoError naming the face when one has other than 3 corners (the records
/// after it are then not where the layout says) or an index out of range.
[[nodiscard]] std::vector<Triangle> read_ply_faces(const std::filesystem::path& path, const PlyRanges& layout,
                                                   std::uint64_t first, std::uint64_t count);

/// The positions of vertices `ids` (ascending, distinct, in range), in that order: read in runs of nearby
/// records. IoError naming the vertex when a coordinate is not finite.
[[nodiscard]] std::vector<Vec3> read_ply_vertices(const std::filesystem::path& path, const PlyRanges& layout,
                                                  std::span<const std::uint32_t> ids);

}  // namespace evenmesh
