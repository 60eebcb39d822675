// Reading a binary PLY by parts (engine/io/ply_ranges.h): every range of faces and set of vertices reads
// back as the whole file does; other layouts are left to the whole-file reader, bad records are named.
#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/io/ply_ranges.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace evenmesh {
namespace {

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("evenmesh_ply_ranges_" + name);
}

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary).write(s.data(), std::streamsize(s.size()));
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}

TEST(PlyRanges, EveryRangeReadsAsTheWholeFile) {
  const TriangleSoup soup = test::icosphere(3);
  for (const bool dbl : {false, true}) {
    const auto path = temp_path(dbl ? "double.ply" : "float.ply");
    WriteOptions w;
    w.double_precision = dbl;
    write_mesh(path, soup, w);
    const ReadResult whole = read_mesh(path);
    const std::optional<PlyRanges> layout = ply_ranges(path);
    ASSERT_TRUE(layout.has_value());
    EXPECT_EQ(layout->vertices, whole.soup.positions.size());
    EXPECT_EQ(layout->faces, whole.soup.triangles.size());
    for (const auto& [first, count] : {std::pair<std::uint64_t, std::uint64_t>{0, 1}, {17, 300}, {0, layout->faces},
                                      {layout->faces - 5, 5}, {100, 0}}) {
      const std::vector<Triangle> faces = read_ply_faces(path, *layout, first, count);
      ASSERT_EQ(faces.size(), count);
      for (std::uint64_t k = 0; k < count; ++k) EXPECT_EQ(faces[k], whole.soup.triangles[first + k]);
    }
    // Vertices far apart and close together (runs), in ascending order.
    std::vector<std::uint32_t> ids = {0, 1, 2, 40, 41, 300, std::uint32_t(layout->vertices - 1)};
    const std::vector<Vec3> at = read_ply_vertices(path, *layout, ids);
    for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(at[i], whole.soup.positions[ids[i]]) << "vertex " << ids[i];
    std::filesystem::remove(path);
  }
}

TEST(PlyRanges, OtherLayoutsAreLeftToTheWholeReader) {
  const TriangleSoup soup = test::icosphere(1);
  const auto ascii = temp_path("ascii.ply");
  WriteOptions w;
  w.binary = false;
  write_mesh(ascii, soup, w);
  EXPECT_FALSE(ply_ranges(ascii).has_value());
  std::filesystem::remove(ascii);
  // A face element before the vertices: its records' offsets cannot be known without reading them.
  const auto faces_first = temp_path("faces_first.ply");
  write_text(faces_first,
             "ply\nformat binary_little_endian 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
             "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_FALSE(ply_ranges(faces_first).has_value());
  std::filesystem::remove(faces_first);
  EXPECT_THROW((void)ply_ranges(temp_path("missing.ply")), IoError);
}

TEST(PlyRanges, AQuadOrAnIndexOutOfRangeIsNamed) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 4; ++v) put(s, float(v & 1)), put(s, float(v >> 1)), put(s, 0.0f);
  put(s, std::uint8_t(3)), put(s, 0), put(s, 1), put(s, 2);
  put(s, std::uint8_t(4)), put(s, 0), put(s, 1), put(s, 3), put(s, 2);
  const auto quad = temp_path("quad.ply");
  write_text(quad, s);
  const std::optional<PlyRanges> layout = ply_ranges(quad);
  ASSERT_TRUE(layout.has_value());
  EXPECT_EQ(read_ply_faces(quad, *layout, 0, 1).size(), 1u);
  try {
    (void)read_ply_faces(quad, *layout, 0, 2);
    ADD_FAILURE() << "a quad was read as a triangle";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 has 4 corners"), std::string::npos) << e.what();
  }
  std::filesystem::remove(quad);

  std::string t = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                  "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  for (int v = 0; v < 3; ++v) put(t, double(v)), put(t, 0.0), put(t, 0.0);
  put(t, std::uint8_t(3)), put(t, 0u), put(t, 1u), put(t, 7u);
  const auto out_of_range = temp_path("range.ply");
  write_text(out_of_range, t);
  const std::optional<PlyRanges> l2 = ply_ranges(out_of_range);
  ASSERT_TRUE(l2.has_value());
  EXPECT_THROW((void)read_ply_faces(out_of_range, *l2, 0, 1), IoError);
  // The file ends before the records its header promises.
  write_text(out_of_range, t.substr(0, t.size() - 6));
  EXPECT_THROW((void)read_ply_faces(out_of_range, *l2, 0, 1), IoError);
  std::filesystem::remove(out_of_range);
}

}  // namespace
}  // namespace evenmesh
