// Reading: the features and quirks of each format, on small hand-written files and on the bundled data.

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>
#include <vector>

namespace evenmesh {
namespace {

ReadResult parse(std::string_view content, MeshFormat format, std::string_view name = "test") {
  return read_mesh_from_memory(std::as_bytes(std::span(content.data(), content.size())), format, name);
}

/// Appends value to s in little- or big-endian byte order.
template <class T>
void put(std::string& s, T value, bool big_endian = false) {
  char b[sizeof value];
  std::memcpy(b, &value, sizeof value);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof value);
  s.append(b, sizeof value);
}

void expect_triangles(const TriangleSoup& soup, const std::vector<Triangle>& expected) {
  ASSERT_EQ(soup.triangles.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(soup.triangles[i], expected[i]) << "triangle " << i;
}

bool has_note_containing(const ReadReport& report, std::string_view text) {
  return std::any_of(report.notes.begin(), report.notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

// ------------------------------------------------------------------------------------------------- format

TEST(IoFormat, FromPathIsCaseInsensitive) {
  EXPECT_EQ(format_from_path("a/b/mesh.obj"), MeshFormat::kObj);
  EXPECT_EQ(format_from_path("MESH.PLY"), MeshFormat::kPly);
  EXPECT_EQ(format_from_path("x.Off"), MeshFormat::kOff);
  EXPECT_EQ(format_from_path("x.sTl"), MeshFormat::kStl);
  EXPECT_THROW(format_from_path("x.3ds"), IoError);
  EXPECT_THROW(format_from_path("noextension"), IoError);
  EXPECT_EQ(format_name(MeshFormat::kPly), "PLY");
}

TEST(IoFormat, MissingFileThrowsIoErrorNamingIt) {
  try {
    read_mesh("/nonexistent-folder/missing.obj");
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/missing.obj"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------- PLY

constexpr std::string_view kSquareVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

TEST(IoPly, AsciiWithCommentsCrlfHeaderAndPolygons) {
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\nelement vertex 5\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\nelement face 3\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n"
      "0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n0.5 2 0\r\n"
      "5 0 1 2 4 3\r\n2 0 1\r\n3 0 1 2\r\n";
  const ReadResult r = parse(ply, MeshFormat::kPly);
  EXPECT_EQ(r.report.encoding, "ascii");
  ASSERT_EQ(r.soup.positions.size(), 5u);
  EXPECT_EQ(r.soup.positions[4], Vec3(0.5, 2, 0));
  expect_triangles(r.soup, {{0, 1, 2}, {0, 2, 4}, {0, 4, 3}, {0, 1, 2}});
  EXPECT_EQ(r.report.polygons_triangulated, 1u);
  EXPECT_EQ(r.report.triangles_from_polygons, 3u);
  EXPECT_EQ(r.report.faces_dropped_too_small, 1u);
}

TEST(IoPly, TristripsAscii) {
  // Strip 1: 0 1 2 3 gives (0,1,2) and, k = 1 odd, (2,1,3). After the restart: 2 3 4 4 5 gives (2,3,4),
  // then (3,4,4) and (4,4,5), which repeat an index and are dropped.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n"
      "10 0 1 2 3 -1 2 3 4 4 5\n";
  const ReadResult r = parse(ply, MeshFormat::kPly);
  expect_triangles(r.soup, {{0, 1, 2}, {2, 1, 3}, {2, 3, 4}});
  EXPECT_EQ(r.report.strip_triangles, 3u);
  EXPECT_EQ(r.report.strip_degenerate_dropped, 2u);
}

TEST(IoPly, TristripsBinaryLikeIgea) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 2\nproperty list int int vertex_indices\nend_header\n";
  for (int i = 0; i < 6; ++i) {
    put(ply, float(i % 2));
    put(ply, float(i / 2));
    put(ply, 0.0f);
  }
  // Two strip records: a restart inside the first one, and a second record that starts afresh.
  for (const std::vector<std::int32_t>& strip :
       {std::vector<std::int32_t>{0, 1, 2, 3, -1, 2, 3, 4}, std::vector<std::int32_t>{2, 3, 4, 5}}) {
    put(ply, static_cast<std::int32_t>(strip.size()));
    for (const std::int32_t i : strip) put(ply, i);
  }
  const ReadResult r = parse(ply, MeshFormat::kPly);
  expect_triangles(r.soup, {{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {2, 3, 4}, {4, 3, 5}});
  EXPECT_EQ(r.report.strip_triangles, 5u);
  EXPECT_EQ(r.report.strip_degenerate_dropped, 0u);
}

TEST(IoPly, BinaryBigEndianDoublesAndUnsignedIndices) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nelement face 2\nproperty list ushort uint vertex_indices\nend_header\n";
  const double v[4][3] = {{0, 0, 0}, {1.25, 0, 0}, {1, 1, -3.5}, {0, 1e-300, 0}};
  for (const auto& p : v) {
    for (const double c : p) put(ply, c, true);
    put(ply, std::uint8_t{200}, true);
  }
  put(ply, std::uint16_t{3}, true);
  for (const std::uint32_t i : {0u, 1u, 2u}) put(ply, i, true);
  put(ply, std::uint16_t{4}, true);
  for (const std::uint32_t i : {0u, 1u, 2u, 3u}) put(ply, i, true);
  const ReadResult r = parse(ply, MeshFormat::kPly);
  EXPECT_EQ(r.report.encoding, "binary_big_endian");
  ASSERT_EQ(r.soup.positions.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.soup.positions[i], Vec3(v[i][0], v[i][1], v[i][2]));
  expect_triangles(r.soup, {{0, 1, 2}, {0, 1, 2}, {0, 2, 3}});
  EXPECT_EQ(r.report.polygons_triangulated, 1u);
  EXPECT_TRUE(has_note_containing(r.report, "red"));
}

struct ScalarType {
  const char* name;
  int size;
  bool is_signed;
  bool is_float;
};

constexpr ScalarType kScalarTypes[] = {
    {"char", 1, true, false},  {"uchar", 1, false, false},  {"short", 2, true, false},  {"ushort", 2, false, false},
    {"int", 4, true, false},   {"uint", 4, false, false},   {"float", 4, true, true},   {"double", 8, true, true},
    {"int8", 1, true, false},  {"uint8", 1, false, false},  {"int16", 2, true, false},  {"uint16", 2, false, false},
    {"int32", 4, true, false}, {"uint32", 4, false, false}, {"float32", 4, true, true}, {"float64", 8, true, true}};

void put_scalar(std::string& s, const ScalarType& t, double v, bool big) {
  if (t.is_float) {
    if (t.size == 4)
      put(s, static_cast<float>(v), big);
    else
      put(s, v, big);
    return;
  }
  switch (t.size) {
    case 1:
      t.is_signed ? put(s, static_cast<std::int8_t>(v), big) : put(s, static_cast<std::uint8_t>(v), big);
      break;
    case 2:
      t.is_signed ? put(s, static_cast<std::int16_t>(v), big) : put(s, static_cast<std::uint16_t>(v), big);
      break;
    default:
      t.is_signed ? put(s, static_cast<std::int32_t>(v), big) : put(s, static_cast<std::uint32_t>(v), big);
      break;
  }
}

TEST(IoPly, EveryScalarTypeForCoordinatesAndIndices) {
  for (const ScalarType& coord : kScalarTypes) {
    for (const ScalarType& index : kScalarTypes) {
      if (index.is_float) continue;
      for (const char* encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(std::string(coord.name) + " coordinates, " + index.name + " indices, " + encoding);
        const bool ascii = std::string_view(encoding) == "ascii";
        const bool big = std::string_view(encoding) == "binary_big_endian";
        std::string ply = std::string("ply\nformat ") + encoding + " 1.0\nelement vertex 3\nproperty " + coord.name +
                          " x\nproperty short extra\nproperty " + coord.name + " y\nproperty " + coord.name +
                          " z\nelement face 1\nproperty list " + index.name + " " + index.name +
                          " vertex_indices\nend_header\n";
        const double values[3][3] = {{1, 2, 3}, {4, 5, 6}, {coord.is_signed ? -7.0 : 7.0, 8, 9}};
        for (const auto& p : values) {
          if (ascii) {
            ply +=
                std::to_string(int(p[0])) + " -1 " + std::to_string(int(p[1])) + " " + std::to_string(int(p[2])) + "\n";
          } else {
            put_scalar(ply, coord, p[0], big);
            put(ply, std::int16_t{-1}, big);
            put_scalar(ply, coord, p[1], big);
            put_scalar(ply, coord, p[2], big);
          }
        }
        if (ascii) {
          ply += "3 2 0 1\n";
        } else {
          for (const double i : {3.0, 2.0, 0.0, 1.0}) put_scalar(ply, index, i, big);
        }
        const ReadResult r = parse(ply, MeshFormat::kPly);
        ASSERT_EQ(r.soup.positions.size(), 3u);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(r.soup.positions[i], Vec3(values[i][0], values[i][1], values[i][2]));
        expect_triangles(r.soup, {{2, 0, 1}});
      }
    }
  }
}

TEST(IoPly, AnyElementOrderAndUnknownElementsWithLists) {
  // face before vertex, an unknown element with a list property first, and a face element with other
  // properties around the index list (including another list).
  std::string ply =
      "ply\nformat binary_little_endian 1.0\n"
      "element edge 2\nproperty list uchar int vertex_indices\nproperty uchar flag\n"
      "element face 2\nproperty uchar red\nproperty list uchar int vertex_index\n"
      "property list uchar float texcoord\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
      "element material 1\nproperty float shininess\nend_header\n";
  auto ints = [&](std::initializer_list<std::int32_t> values) {
    for (const std::int32_t v : values) put(ply, v);
  };
  // edge records: a list and a flag
  put(ply, std::uint8_t{2}), ints({0, 1}), put(ply, std::uint8_t{7});
  put(ply, std::uint8_t{0}), put(ply, std::uint8_t{7});
  // face records: red, the index list, the texcoord list
  put(ply, std::uint8_t{9}), put(ply, std::uint8_t{5}), ints({0, 1, 2, 3, 0}), put(ply, std::uint8_t{0});
  put(ply, std::uint8_t{1}), put(ply, std::uint8_t{3}), ints({3, 2, 1}), put(ply, std::uint8_t{2}), put(ply, 0.5f),
      put(ply, 0.25f);
  for (int i = 0; i < 4; ++i) put(ply, float(i)), put(ply, float(-i)), put(ply, 0.0f), put(ply, 1.0f);
  put(ply, 3.0f);
  const ReadResult r = parse(ply, MeshFormat::kPly);
  ASSERT_EQ(r.soup.positions.size(), 4u);
  EXPECT_EQ(r.soup.positions[3], Vec3(3, -3, 0));
  // The first face has corners 0 1 2 3 0 (a pentagon with a repeated corner: triangulated as given).
  expect_triangles(r.soup, {{0, 1, 2}, {0, 2, 3}, {0, 3, 0}, {3, 2, 1}});
  EXPECT_EQ(r.report.polygons_triangulated, 1u);
  EXPECT_TRUE(has_note_containing(r.report, "edge"));
  EXPECT_TRUE(has_note_containing(r.report, "material"));
  EXPECT_TRUE(has_note_containing(r.report, "nx"));
}

// An `edge` element with vertex1 and vertex2 gives feature edges (other properties skipped); an index out of
// range is an error naming the edge record.
TEST(IoPly, EdgeElementGivesFeatureEdges) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement edge 2\nproperty uchar red\nproperty int vertex2\n"
      "property int vertex1\nelement face 2\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n";
  const ReadResult r = parse(head + "255 1 0\n0 3 1\n3 0 1 2\n3 1 3 2\n", MeshFormat::kPly);
  EXPECT_EQ(r.soup.triangles.size(), 2u);
  const std::vector<std::array<std::uint32_t, 2>> expected{{0, 1}, {1, 3}};
  EXPECT_EQ(r.feature_edges, expected);
  EXPECT_FALSE(has_note_containing(r.report, "edge"));
  try {
    parse(head + "255 1 0\n0 4 1\n3 0 1 2\n3 1 3 2\n", MeshFormat::kPly);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("edge 1: index 4 out of range"), std::string::npos) << e.what();
  }
  const std::string float_ends =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement edge 0\nproperty float vertex1\nproperty int vertex2\n"
      "end_header\n0 0 0\n";
  EXPECT_THROW(parse(float_ends, MeshFormat::kPly), IoError);
}

TEST(IoPly, PointCloudWithoutFaces) {
  const std::string ply = std::string(
                              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                              "property float y\nproperty float z\nend_header\n") +
                          std::string(kSquareVertices);
  const ReadResult r = parse(ply, MeshFormat::kPly);
  EXPECT_EQ(r.soup.positions.size(), 4u);
  EXPECT_TRUE(r.soup.triangles.empty());
}

// ------------------------------------------------------------------------------------------------- OBJ

TEST(IoObj, AllCornerFormsRelativeIndicesAndIgnoredStatements) {
  const std::string obj =
      "# comment\r\nmtllib x.mtl\r\no thing\r\ng group one\r\ns 1\r\nusemtl red\r\n\r\n"
      "v 0 0 0\r\nv 1 0 0 1.0\r\nv 1 1 0\r\nv 0 1 0\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvn 0 0 1\r\n"
      "f 1 2 3\r\n"
      "f 1/1 2/2 3/3\r\n"
      "f 1/1/1 2/2/1 3/3/1\r\n"
      "f 1//1 2//1 3//1 # trailing comment\r\n"
      "f -4 -3 -2\r\n"
      "f 1/1/1 2/2/1 3/3/1 4/1/1\r\n"
      "f 1 2\r\n"
      "l 1 2\r\np 3\r\n"
      "v 5 5 5\r\n"
      "f -1 1 2\r\n";
  const ReadResult r = parse(obj, MeshFormat::kObj);
  ASSERT_EQ(r.soup.positions.size(), 5u);
  EXPECT_EQ(r.soup.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(r.soup.positions[4], Vec3(5, 5, 5));
  expect_triangles(r.soup, {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 2, 3}, {4, 0, 1}});
  EXPECT_EQ(r.report.polygons_triangulated, 1u);
  EXPECT_EQ(r.report.triangles_from_polygons, 2u);
  EXPECT_EQ(r.report.faces_dropped_too_small, 1u);
  EXPECT_EQ(r.report.encoding, "ascii");
}

TEST(IoObj, FacesMayReferToVerticesDefinedLater) {
  const ReadResult r = parse("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::kObj);
  expect_triangles(r.soup, {{0, 1, 2}});
}

TEST(IoObj, UnknownStatementsAreNoted) {
  const ReadResult r = parse("v 0 0 0\ncstype bspline\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::kObj);
  EXPECT_EQ(r.soup.triangles.size(), 1u);
  EXPECT_TRUE(has_note_containing(r.report, "cstype"));
}

// Line statements are feature edges, segment by segment (relative indices and texture parts as in faces);
// a line of one vertex is an error with its line number.
TEST(IoObj, LinesAreFeatureEdges) {
  const ReadResult r =
      parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\nl 1 2/1 -1\nl 3 2\n", MeshFormat::kObj);
  EXPECT_EQ(r.soup.triangles.size(), 2u);
  const std::vector<std::array<std::uint32_t, 2>> expected{{0, 1}, {1, 3}, {2, 1}};
  EXPECT_EQ(r.feature_edges, expected);
  EXPECT_THROW(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 2\n", MeshFormat::kObj), IoError);
  try {
    parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 2\n", MeshFormat::kObj);
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(":5: "), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------- OFF

TEST(IoOff, CountsOnHeaderLineCommentsAndPolygons) {
  const std::string off =
      "# leading comment\nOFF 5 3 0 # counts on the header line\n"
      "0 0 0\n1 0 0 # a comment\n\n1 1 0\n0 1 0\n0.5 2 0\n"
      "# faces\n4 0 1 2 3\n3 2 4 3 255 0 0\n2 0 1\n";
  const ReadResult r = parse(off, MeshFormat::kOff);
  ASSERT_EQ(r.soup.positions.size(), 5u);
  expect_triangles(r.soup, {{0, 1, 2}, {0, 2, 3}, {2, 4, 3}});
  EXPECT_EQ(r.report.polygons_triangulated, 1u);
  EXPECT_EQ(r.report.faces_dropped_too_small, 1u);
}

TEST(IoOff, ColourAndNormalVariants) {
  for (const char* header : {"COFF", "NOFF", "CNOFF", "STOFF"}) {
    SCOPED_TRACE(header);
    const std::string off =
        std::string(header) + "\n3 1 0\n0 0 0 0.1 0.2 0.3 1\n1 0 0 0.1 0.2 0.3 1\n0 1 0 0.1 0.2 0.3 1\n3 0 1 2\n";
    const ReadResult r = parse(off, MeshFormat::kOff);
    ASSERT_EQ(r.soup.positions.size(), 3u);
    EXPECT_EQ(r.soup.positions[2], Vec3(0, 1, 0));
    expect_triangles(r.soup, {{0, 1, 2}});
  }
  EXPECT_THROW(parse("4OFF\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n", MeshFormat::kOff), IoError);
  EXPECT_THROW(parse("OFF BINARY\n", MeshFormat::kOff), IoError);
}

// ------------------------------------------------------------------------------------------------- STL

TEST(IoStl, AsciiIsWeldedAndCaseInsensitive) {
  const std::string stl =
      "solid square\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 1 1 0\n"
      "    endloop\n  endfacet\n"
      "  FACET NORMAL 0 0 1\n    OUTER LOOP\n      VERTEX 0 0 0\n      VERTEX 1 1 0\n      VERTEX 0 1 -0\n"
      "    ENDLOOP\n  ENDFACET\n"
      "endsolid square\n"
      "solid second\nfacet normal 0 0 0\nouter loop\nvertex 1 1 0\nvertex 2 2 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid\n";
  const ReadResult r = parse(stl, MeshFormat::kStl);
  EXPECT_EQ(r.report.encoding, "ascii");
  ASSERT_EQ(r.soup.positions.size(), 5u);
  expect_triangles(r.soup, {{0, 1, 2}, {0, 2, 3}, {2, 4, 3}});
}

TEST(IoStl, BinaryStartingWithSolidIsDecidedBySize) {
  std::string stl = "solid but actually binary";
  stl.resize(80, ' ');
  put(stl, std::uint32_t{2});
  const float tri[2][4][3] = {{{0, 0, 1}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}},
                              {{0, 0, 1}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  for (const auto& facet : tri) {
    for (const auto& v : facet)
      for (const float c : v) put(stl, c);
    put(stl, std::uint16_t{0});
  }
  const ReadResult r = parse(stl, MeshFormat::kStl);
  EXPECT_EQ(r.report.encoding, "binary_little_endian");
  ASSERT_EQ(r.soup.positions.size(), 4u);
  expect_triangles(r.soup, {{0, 1, 2}, {0, 2, 3}});
}

// ------------------------------------------------------------------------------------------------- data

TEST(IoData, CamelheadOffWithCrlf) {
  const ReadResult r = read_mesh(test::data_dir() / "camelhead.off");
  EXPECT_EQ(r.report.format, MeshFormat::kOff);
  EXPECT_EQ(r.soup.positions.size(), 11381u);
  EXPECT_EQ(r.soup.triangles.size(), 22704u);
  EXPECT_EQ(r.report.polygons_triangulated, 0u);
}

TEST(IoData, FertilityOff) {
  const ReadResult r = read_mesh(test::data_dir() / "fertility.off");
  EXPECT_EQ(r.soup.positions.size(), 4494u);
  EXPECT_EQ(r.soup.triangles.size(), 9000u);
  EXPECT_EQ(r.soup.positions[0], Vec3(5.47789, 31.1822, 10.7274));
}

TEST(IoData, BeetleObjWithNormalIndices) {
  const ReadResult r = read_mesh(test::data_dir() / "beetle.obj");
  EXPECT_EQ(r.report.format, MeshFormat::kObj);
  EXPECT_EQ(r.soup.positions.size(), 1148u);
  EXPECT_EQ(r.soup.triangles.size(), 2053u);
  EXPECT_EQ(r.soup.triangles[0], (Triangle{0, 1, 2}));
}

TEST(IoData, IgeaTristripsIfBundled) {
  const auto path = test::data_dir() / "igea.ply";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "igea.ply is not in data/";
  const ReadResult r = read_mesh(path);
  EXPECT_EQ(r.soup.positions.size(), 134345u);
  EXPECT_EQ(r.soup.triangles.size(), 268686u);
  EXPECT_EQ(r.report.strip_triangles, 268686u);
  EXPECT_EQ(r.report.strip_degenerate_dropped, 0u);
}

}  // namespace
}  // namespace evenmesh
