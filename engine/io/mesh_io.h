#pragma once
// Reading and writing triangle and polygon meshes: OBJ, PLY (ASCII, binary little and big endian), OFF, STL
// (ASCII and binary), the format chosen from the file extension (case-insensitive). OBJ and PLY also carry
// feature edges (OBJ `l` lines, a PLY `edge` element). All functions are re-entrant; no global state.

#include "engine/mesh/soup.h"

#include <cstddef>
#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace evenmesh {

enum class MeshFormat { kObj, kPly, kOff, kStl };

/// The format for a path's extension (.obj, .ply, .off, .stl; any case). Throws IoError for others.
MeshFormat format_from_path(const std::filesystem::path& path);
std::string_view format_name(MeshFormat format);

/// What a reader saw besides the triangles.
struct ReadReport {
  MeshFormat format = MeshFormat::kObj;
  std::string encoding;                      ///< "ascii", "binary_little_endian", "binary_big_endian"
  std::size_t polygons_triangulated = 0;     ///< faces with more than 3 corners, split into fans
  std::size_t triangles_from_polygons = 0;   ///< triangles those fans produced
  std::size_t faces_dropped_too_small = 0;   ///< faces with fewer than 3 corners
  std::size_t strip_triangles = 0;           ///< triangles decoded from PLY tristrips
  std::size_t strip_degenerate_dropped = 0;  ///< strip triangles with a repeated index, dropped
  std::vector<std::string> notes;            ///< human-readable remarks (skipped properties, ...)
};

struct ReadResult {
  TriangleSoup soup;
  ReadReport report;
  /// Edges the file marks as features (OBJ `l` polylines, segment by segment; the PLY `edge` element's
  /// vertex1/vertex2), as pairs of soup vertex indices, in range; not checked against the faces here.
  std::vector<std::array<std::uint32_t, 2>> feature_edges;
};

/// Reads a mesh file. Never crashes on malformed input: throws IoError (missing file, unknown extension,
/// malformed content) with a message that names the file and the line (text formats) or byte offset
/// (binary formats) of the problem. Polygons are triangulated as fans and counted in the ReadReport.
ReadResult read_mesh(const std::filesystem::path& path);

/// Parses a mesh held in memory; `name` is used in error messages. Used by tests and fuzzers.
ReadResult read_mesh_from_memory(std::span<const std::byte> data, MeshFormat format, std::string_view name);

/// A named per-vertex scalar attribute to write along with the mesh (PLY only: a float property;
/// other formats ignore it).
struct VertexScalarProperty {
  std::string name;
  std::span<const float> values;  ///< one value per vertex
};

struct WriteOptions {
  bool binary = true;  ///< PLY and STL: binary little endian (default) or ASCII. OBJ and OFF are always ASCII.
  /// PLY: coordinates as double (`property double x`) instead of float. OBJ and OFF write the shortest text
  /// that reads back as the same double; STL has floats only.
  bool double_precision = false;
  std::vector<VertexScalarProperty> vertex_properties;  ///< extra per-vertex values (PLY)
  /// Feature edges to write with the mesh, as vertex index pairs: OBJ `l` lines, a PLY `edge` element
  /// (vertex1, vertex2). OFF and STL have no place for them: IoError when this is not empty.
  std::span<const std::array<std::uint32_t, 2>> edges;
};

/// Writes a triangle mesh. Format from the extension. Throws IoError; the file is written to a temporary
/// file in the destination folder and renamed into place, so a failed write never leaves a partial file.
void write_mesh(const std::filesystem::path& path, const TriangleSoup& soup, const WriteOptions& options = {});

/// Writes triangles given as arrays (for example a compacted Mesh's positions() and corner_vertices()),
/// without building a soup first.
void write_mesh(const std::filesystem::path& path, std::span<const Vec3> positions, std::span<const Triangle> triangles,
                const WriteOptions& options = {});

/// Writes a polygon mesh (OBJ, PLY, OFF; STL triangulates the polygons as fans).
void write_mesh(const std::filesystem::path& path, const PolygonSoup& soup, const WriteOptions& options = {});

/// Writes `bytes` to `path` through a temporary file in the same folder and an atomic rename.
/// Shared by the mesh writers and the report writers of the tools.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace evenmesh
