#include "engine/io/mesh_io.h"

#include "engine/core/error.h"
#include "engine/io/io_internal.h"
#include "engine/io/text_scanner.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <memory>
#include <system_error>
#include <unordered_set>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace evenmesh {
namespace {

std::string errno_text(int error) { return std::error_code(error, std::generic_category()).message(); }

/// The bytes of a file, read with one pass of read(2) into a buffer sized from fstat (chunked for files
/// whose size is unknown, such as pipes).
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path) {
    const std::string name = path.string();
    int fd;
    do {
      fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) detail::throw_io(name, "cannot open: " + errno_text(errno));
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) detail::throw_io(name, "cannot stat: " + errno_text(errno));
    if (S_ISDIR(st.st_mode)) detail::throw_io(name, "is a directory");
    std::size_t capacity = S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) : std::size_t{1} << 20;
    data_ = std::make_unique_for_overwrite<std::byte[]>(capacity);
    advise_huge_pages(data_.get(), capacity);
    for (;;) {
      if (size_ == capacity) {
        if (S_ISREG(st.st_mode)) break;  // the size fstat gave; ignore a file growing while we read
        auto bigger = std::make_unique_for_overwrite<std::byte[]>(capacity * 2);
        std::copy(data_.get(), data_.get() + size_, bigger.get());
        data_ = std::move(bigger);
        capacity *= 2;
      }
      const ::ssize_t got = ::read(fd, data_.get() + size_, capacity - size_);
      if (got < 0) {
        if (errno == EINTR) continue;
        detail::throw_io(name, "read failed: " + errno_text(errno));
      }
      if (got == 0) break;
      size_ += static_cast<std::size_t>(got);
    }
  }
  [[nodiscard]] std::span<const std::byte> bytes() const { return {data_.get(), size_}; }

 private:
  std::unique_ptr<std::byte[]> data_;
  std::size_t size_ = 0;
};

bool valid_property_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return c > ' ' && c < 0x7f; });
}

/// Checks what can be checked before the destination's temporary file is created.
void validate_options(const std::filesystem::path& path, MeshFormat format, std::size_t num_vertices,
                      const WriteOptions& options) {
  if (!options.edges.empty() && (format == MeshFormat::kOff || format == MeshFormat::kStl))
    throw IoError(path.string() + ": " + std::string(format_name(format)) +
                  " cannot hold feature edges; write OBJ or PLY");
  for (std::size_t e = 0; e < options.edges.size(); ++e)
    for (const std::uint32_t v : options.edges[e])
      if (v >= num_vertices)
        throw IoError(path.string() + ": feature edge " + std::to_string(e) + " uses vertex " + std::to_string(v) +
                      " but the mesh has " + std::to_string(num_vertices) + " vertices");
  if (format != MeshFormat::kPly) return;
  std::unordered_set<std::string_view> seen = {"x", "y", "z"};
  for (const VertexScalarProperty& p : options.vertex_properties) {
    if (!valid_property_name(p.name))
      throw IoError(path.string() + ": invalid vertex property name " + detail::quote_token(p.name));
    if (!seen.insert(p.name).second) throw IoError(path.string() + ": duplicate vertex property name '" + p.name + "'");
    if (p.values.size() != num_vertices)
      throw IoError(path.string() + ": vertex property '" + p.name + "' has " + std::to_string(p.values.size()) +
                    " values for " + std::to_string(num_vertices) + " vertices");
  }
}

void write_view(const std::filesystem::path& path, const detail::FaceView& mesh, const WriteOptions& options) {
  const MeshFormat format = format_from_path(path);
  validate_options(path, format, mesh.positions().size(), options);
  detail::AtomicOutputFile out(path);
  switch (format) {
    case MeshFormat::kObj:
      detail::write_obj(out, mesh, options.edges);
      break;
    case MeshFormat::kOff:
      detail::write_off(out, mesh);
      break;
    case MeshFormat::kPly:
      detail::write_ply(out, mesh, options);
      break;
    case MeshFormat::kStl:
      detail::write_stl(out, mesh, options.binary);
      break;
  }
  out.commit();
}

}  // namespace

MeshFormat format_from_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; });
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  throw IoError(path.string() + ": unknown mesh format " +
                (ext.empty() ? std::string("(no file extension)") : "'" + path.extension().string() + "'") +
                "; expected .obj, .ply, .off or .stl");
}

std::string_view format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kStl:
      return "STL";
  }
  return "unknown";
}

ReadResult read_mesh(const std::filesystem::path& path) {
  const MeshFormat format = format_from_path(path);
  const FileBytes file(path);
  return read_mesh_from_memory(file.bytes(), format, path.string());
}

ReadResult read_mesh_from_memory(std::span<const std::byte> data, MeshFormat format, std::string_view name) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  switch (format) {
    case MeshFormat::kObj:
      return detail::read_obj(text, name);
    case MeshFormat::kOff:
      return detail::read_off(text, name);
    case MeshFormat::kPly:
      return detail::read_ply(data, name);
    case MeshFormat::kStl:
      return detail::read_stl(data, name);
  }
  detail::throw_io(name, "unknown mesh format");
}

void write_mesh(const std::filesystem::path& path, const TriangleSoup& soup, const WriteOptions& options) {
  write_view(path, detail::FaceView(soup), options);
}

void write_mesh(const std::filesystem::path& path, std::span<const Vec3> positions, std::span<const Triangle> triangles,
                const WriteOptions& options) {
  write_view(path, detail::FaceView(positions, triangles), options);
}

void write_mesh(const std::filesystem::path& path, const PolygonSoup& soup, const WriteOptions& options) {
  const auto& off = soup.offsets;
  bool ok = !off.empty() && off.front() == 0 && off.back() == soup.indices.size();
  for (std::size_t f = 1; ok && f < off.size(); ++f) ok = off[f - 1] <= off[f];
  if (!ok)
    throw IoError(path.string() + ": invalid polygon soup (offsets must start at 0, never decrease and end at " +
                  std::to_string(soup.indices.size()) + ", the number of indices)");
  write_view(path, detail::FaceView(soup), options);
}

namespace detail {

std::size_t FaceView::max_face_size() const {
  if (!polygons_) return triangles_.empty() ? 0 : 3;
  std::size_t m = 0;
  for (std::size_t f = 0; f + 1 < offsets_.size(); ++f) m = std::max<std::size_t>(m, offsets_[f + 1] - offsets_[f]);
  return m;
}

std::size_t FaceView::num_fan_triangles() const {
  if (!polygons_) return triangles_.size();
  std::size_t n = 0;
  for (std::size_t f = 0; f + 1 < offsets_.size(); ++f) {
    const std::size_t k = offsets_[f + 1] - offsets_[f];
    if (k >= 3) n += k - 2;
  }
  return n;
}

void check_position(const AtomicOutputFile& out, const Vec3& p, std::size_t v) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
    out.fail("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
}

char* append_double(char* p, double v) { return std::to_chars(p, p + 32, v).ptr; }
char* append_float(char* p, float v) { return std::to_chars(p, p + 32, v).ptr; }
char* append_uint(char* p, std::uint64_t v) { return std::to_chars(p, p + 32, v).ptr; }

}  // namespace detail
}  // namespace evenmesh
