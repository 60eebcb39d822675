// Round trips: write a soup, read it back, compare. ASCII formats written with shortest round-trip
// formatting give the same doubles back; PLY stores floats, so it gives back the float-rounded values exactly;
// binary STL likewise. STL has no shared vertices: the reader welds equal positions.

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "tests/support/files.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <numbers>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace evenmesh {
namespace {

namespace fs = std::filesystem;

using TempDir = test::ScratchDir;

using test::file_text;

struct Case {
  const char* ext;
  bool binary;
  bool float_precision;  // positions stored as float
  bool welds;            // STL: indices are rebuilt from positions
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.ext) + (info.param.binary ? "_binary" : "_ascii");
}

const Case kCases[] = {{"obj", false, false, false}, {"off", false, false, false}, {"ply", true, true, false},
                       {"ply", false, true, false},  {"stl", true, true, true},    {"stl", false, false, true}};

/// x rounded to float. Not inlined on purpose: GCC 12.2 at -O2 and above (SLP vectorizer) miscompiles
/// {double(float(p.x())), double(float(p.y())), double(float(p.z()))} into a vector that rounds only x.
[[gnu::noinline]] double float_rounded(double x) { return static_cast<double>(static_cast<float>(x)); }

Vec3 stored(const Vec3& p, bool float_precision) {
  if (!float_precision) return p;
  return Vec3(float_rounded(p.x()), float_rounded(p.y()), float_rounded(p.z()));
}

/// A soup whose coordinates need all 17 significant digits, plus -0.0 and tiny and large magnitudes.
TriangleSoup awkward_values() {
  TriangleSoup s;
  s.positions = {{0.1, 1.0 / 3.0, -0.0},
                 {1e-30, -2.5e20, 12345.678901234567},
                 {std::nextafter(1.0, 2.0), -1e-7, 3},
                 {0.3, 0.2, 0.1}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

void expect_round_trip(const TriangleSoup& original, const ReadResult& back, const Case& c) {
  if (!c.welds) {
    ASSERT_EQ(back.soup.positions.size(), original.positions.size());
    ASSERT_EQ(back.soup.triangles.size(), original.triangles.size());
    for (std::size_t v = 0; v < original.positions.size(); ++v) {
      const Vec3 want = stored(original.positions[v], c.float_precision);
      ASSERT_EQ(back.soup.positions[v], want) << "vertex " << v << std::setprecision(17) << ": got "
                                              << back.soup.positions[v].transpose() << ", want " << want.transpose();
      // The sign of zero survives too (it would not with a "%g"-style writer that prints "-0" as "0").
      for (int k = 0; k < 3; ++k) ASSERT_EQ(std::signbit(back.soup.positions[v][k]), std::signbit(want[k]));
    }
    for (std::size_t f = 0; f < original.triangles.size(); ++f)
      ASSERT_EQ(back.soup.triangles[f], original.triangles[f]) << "triangle " << f;
    return;
  }
  // STL: every referenced distinct position becomes one vertex, in order of first use.
  ASSERT_EQ(back.soup.triangles.size(), original.triangles.size());
  for (std::size_t f = 0; f < original.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(back.soup.positions[back.soup.triangles[f][k]],
                stored(original.positions[original.triangles[f][k]], c.float_precision))
          << "triangle " << f << " corner " << k;
}

class IoRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(IoRoundTrip, GeneratedMeshes) {
  const Case c = GetParam();
  const TempDir dir;
  const std::pair<const char*, TriangleSoup> meshes[] = {{"icosphere2", test::icosphere(2)},
                                                         {"torus", test::torus(12, 8)},
                                                         {"grid", test::grid(7, 5, 0.1, true)},
                                                         {"awkward", awkward_values()},
                                                         {"empty", TriangleSoup{}}};
  for (const auto& [name, soup] : meshes) {
    SCOPED_TRACE(name);
    const fs::path path = dir.path() / (std::string(name) + "." + c.ext);
    WriteOptions options;
    options.binary = c.binary;
    write_mesh(path, soup, options);
    const ReadResult back = read_mesh(path);
    EXPECT_EQ(back.report.encoding, c.binary ? "binary_little_endian" : "ascii");
    expect_round_trip(soup, back, c);
    if (c.welds && std::string_view(name) != "grid" && std::string_view(name) != "empty") {
      EXPECT_EQ(back.soup.positions.size(), soup.positions.size());  // welding restores the shared vertices
    }
  }
}

TEST_P(IoRoundTrip, LargeMeshCrossesTheWriteBuffer) {
  const Case c = GetParam();
  const TempDir dir;
  const TriangleSoup soup = test::icosphere(6);  // 40,962 vertices, 81,920 triangles: several MiB of output
  const fs::path path = dir.path() / (std::string("big.") + c.ext);
  WriteOptions options;
  options.binary = c.binary;
  write_mesh(path, soup, options);
  EXPECT_GT(fs::file_size(path), std::uintmax_t{1} << 20);
  const ReadResult back = read_mesh(path);
  expect_round_trip(soup, back, c);
  if (c.welds) {
    EXPECT_EQ(back.soup.positions.size(), soup.positions.size());
  }
}

TEST_P(IoRoundTrip, PolygonSoup) {
  const Case c = GetParam();
  const TempDir dir;
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1.5, 2, 0}, {0.5, 2.5, 0}};
  const std::vector<std::vector<std::uint32_t>> faces = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 6, 7}, {4, 5, 6}};
  for (const auto& f : faces) {
    soup.indices.insert(soup.indices.end(), f.begin(), f.end());
    soup.offsets.push_back(static_cast<std::uint32_t>(soup.indices.size()));
  }
  const fs::path path = dir.path() / (std::string("poly.") + c.ext);
  WriteOptions options;
  options.binary = c.binary;
  write_mesh(path, soup, options);
  const ReadResult back = read_mesh(path);
  // Fans: (f0, f1, f2), (f0, f2, f3), ...
  TriangleSoup fan;
  fan.positions = soup.positions;
  for (const auto& f : faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) fan.triangles.push_back({f[0], f[k], f[k + 1]});
  expect_round_trip(fan, back, c);
  if (c.welds) {
    EXPECT_EQ(back.report.polygons_triangulated, 0u);  // the writer triangulated them
  } else {
    EXPECT_EQ(back.report.polygons_triangulated, 3u);
    EXPECT_EQ(back.report.triangles_from_polygons, 6u);
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, IoRoundTrip, ::testing::ValuesIn(kCases), case_name);

TEST(IoRoundTripPly, FacesWithMoreThan255CornersUseWiderCounts) {
  const TempDir dir;
  PolygonSoup soup;
  for (int i = 0; i < 300; ++i) {
    const double a = 2 * std::numbers::pi * i / 300;
    soup.positions.emplace_back(std::cos(a), std::sin(a), 0);
    soup.indices.push_back(static_cast<std::uint32_t>(i));
  }
  soup.offsets.push_back(300);
  for (const bool binary : {true, false}) {
    const fs::path path = dir.path() / "disk.ply";
    WriteOptions options;
    options.binary = binary;
    write_mesh(path, soup, options);
    EXPECT_NE(file_text(path).find("property list uint int vertex_indices"), std::string::npos);
    const ReadResult back = read_mesh(path);
    EXPECT_EQ(back.soup.triangles.size(), 298u);
    EXPECT_EQ(back.report.polygons_triangulated, 1u);
    EXPECT_EQ(back.report.triangles_from_polygons, 298u);
  }
}

TEST(IoRoundTripPly, ExtraVertexPropertiesAreWrittenAndSkippedOnRead) {
  const TempDir dir;
  const TriangleSoup soup = test::icosphere(1);
  std::vector<float> quality(soup.positions.size()), label(soup.positions.size());
  for (std::size_t i = 0; i < quality.size(); ++i) {
    quality[i] = 0.5f * float(i);
    label[i] = float(i % 3);
  }
  for (const bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const fs::path path = dir.path() / "q.ply";
    WriteOptions options;
    options.binary = binary;
    options.vertex_properties = {{"quality", quality}, {"label", label}};
    write_mesh(path, soup, options);
    const std::string text = file_text(path);
    EXPECT_NE(text.find("property float x\nproperty float y\nproperty float z\nproperty float quality\n"
                        "property float label\n"),
              std::string::npos);
    const ReadResult back = read_mesh(path);
    expect_round_trip(soup, back, {"ply", binary, true, false});
    const bool noted = std::any_of(back.report.notes.begin(), back.report.notes.end(), [](const std::string& n) {
      return n.find("quality") != std::string::npos && n.find("label") != std::string::npos;
    });
    EXPECT_TRUE(noted);
    if (!binary) {
      EXPECT_NE(text.find(" 0.5 1\n"), std::string::npos);  // vertex 1: quality 0.5, label 1
    }
  }
  // Other formats ignore the properties.
  WriteOptions options;
  options.vertex_properties = {{"quality", quality}};
  write_mesh(dir.path() / "q.obj", soup, options);
  EXPECT_EQ(read_mesh(dir.path() / "q.obj").soup.positions.size(), soup.positions.size());
}

// Feature edges written with the mesh (PLY edge element, binary and ASCII; OBJ l lines) read back as given;
// OFF and STL refuse them.
TEST(IoRoundTrip, FeatureEdgesAreWrittenAndReadBack) {
  const TempDir dir;
  const TriangleSoup soup = test::grid(3, 2);
  const std::vector<std::array<std::uint32_t, 2>> edges{{0, 1}, {1, 2}, {5, 4}};
  WriteOptions options;
  options.edges = edges;
  for (const char* name : {"e.ply", "e-ascii.ply", "e.obj"}) {
    SCOPED_TRACE(name);
    options.binary = std::string(name) != "e-ascii.ply";
    write_mesh(dir.path() / name, soup, options);
    const ReadResult back = read_mesh(dir.path() / name);
    EXPECT_EQ(back.soup.triangles, soup.triangles);
    EXPECT_EQ(back.feature_edges, edges);
  }
  for (const char* name : {"e.off", "e.stl"}) {
    EXPECT_THROW(write_mesh(dir.path() / name, soup, options), IoError) << name;
    EXPECT_FALSE(fs::exists(dir.path() / name)) << name;
  }
  const std::vector<std::array<std::uint32_t, 2>> out_of_range{{0, 99}};
  options.edges = out_of_range;
  EXPECT_THROW(write_mesh(dir.path() / "bad.ply", soup, options), IoError);
  EXPECT_FALSE(fs::exists(dir.path() / "bad.ply"));
}

// Double coordinates (WriteOptions::double_precision) read back bit for bit, binary and ASCII; floats do not.
TEST(IoRoundTripPly, DoubleCoordinatesReadBackExactly) {
  const TempDir dir;
  TriangleSoup soup = test::icosphere(1);
  for (Vec3& p : soup.positions) p = 15.0 * p + Vec3(0.1, 0.2, 0.3);  // not float-representable
  for (const bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    WriteOptions options;
    options.binary = binary;
    options.double_precision = true;
    write_mesh(dir.path() / "d.ply", soup, options);
    EXPECT_NE(file_text(dir.path() / "d.ply").find("property double x\nproperty double y\nproperty double z\n"),
              std::string::npos);
    const ReadResult back = read_mesh(dir.path() / "d.ply");
    EXPECT_EQ(back.soup.positions, soup.positions);
    EXPECT_EQ(back.soup.triangles, soup.triangles);
    options.double_precision = false;
    write_mesh(dir.path() / "f.ply", soup, options);
    EXPECT_NE(read_mesh(dir.path() / "f.ply").soup.positions, soup.positions);
  }
}

TEST(IoRoundTripPly, DefaultHeaderLayout) {
  const TempDir dir;
  write_mesh(dir.path() / "t.ply", test::grid(1, 1));
  const std::string text = file_text(dir.path() / "t.ply");
  EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(text.find("element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"),
            std::string::npos);
  const std::size_t header = text.find("end_header\n") + 11;
  EXPECT_EQ(text.size(), header + 4 * 12 + 2 * 13);
}

TEST(IoRoundTripStl, BinaryIcosphereWeldsBackToTheOriginalVertexCount) {
  const TempDir dir;
  const TriangleSoup soup = test::icosphere(3);
  write_mesh(dir.path() / "sphere.stl", soup);
  EXPECT_EQ(fs::file_size(dir.path() / "sphere.stl"), 84 + 50 * soup.triangles.size());
  EXPECT_NE(file_text(dir.path() / "sphere.stl").rfind("solid", 0), 0u);  // binary must not look like ASCII
  const ReadResult back = read_mesh(dir.path() / "sphere.stl");
  EXPECT_EQ(back.report.encoding, "binary_little_endian");
  EXPECT_EQ(back.soup.positions.size(), soup.positions.size());
  EXPECT_EQ(back.soup.triangles.size(), soup.triangles.size());
}

TEST(IoRoundTripStl, FacetNormalsPointOutwardsOnASphere) {
  const TempDir dir;
  const TriangleSoup soup = test::icosphere(1);
  write_mesh(dir.path() / "s.stl", soup);
  const std::string bytes = file_text(dir.path() / "s.stl");
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    float n[3];
    std::memcpy(n, bytes.data() + 84 + 50 * f, sizeof n);
    const auto& t = soup.triangles[f];
    const Vec3 centre = (soup.positions[t[0]] + soup.positions[t[1]] + soup.positions[t[2]]) / 3;
    EXPECT_NEAR(Vec3(n[0], n[1], n[2]).norm(), 1.0, 1e-6);
    EXPECT_GT(Vec3(n[0], n[1], n[2]).dot(centre), 0.0);
  }
}

TEST(IoRoundTripPly, PolygonSoupVertexPropertyValuesReadBackExactly) {
  // What `evenmesh dual --lj` writes: polygons plus one float per vertex. The reader skips the property, so
  // its values are checked on the bytes / text of the vertex records (x y z value).
  const TempDir dir;
  PolygonSoup soup;
  for (int i = 0; i < 7; ++i) soup.positions.push_back(Vec3(std::cos(i), std::sin(i), 0.1 * i));
  soup.indices = {0, 1, 2, 3, 4, 5, 0, 5, 6, 2, 1};  // a hexagon and a pentagon
  soup.offsets = {0, 6, 11};
  const std::vector<float> values{-33.4f, 1.21f, -16.94f, -2.99f, 0.0f, 1e-30f, -7.125f};
  for (const bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const fs::path path = dir.path() / "dual.ply";
    WriteOptions options;
    options.binary = binary;
    options.vertex_properties = {{"lj_potential", values}};
    write_mesh(path, soup, options);
    const std::string text = file_text(path);
    const std::size_t body = text.find("end_header\n") + 11;
    ASSERT_NE(text.find("property float z\nproperty float lj_potential\nelement face 2\n"), std::string::npos);
    for (std::size_t v = 0; v < values.size(); ++v) {
      float record[4];
      if (binary) {
        for (int k = 0; k < 4; ++k) {  // little endian, whatever this machine's order
          std::uint32_t bits = 0;
          for (int b = 3; b >= 0; --b) bits = (bits << 8) | std::uint8_t(text[body + 16 * v + 4 * k + b]);
          std::memcpy(&record[k], &bits, 4);
        }
      } else {
        std::istringstream lines(text.substr(body));
        std::string line;
        for (std::size_t i = 0; i <= v; ++i) std::getline(lines, line);
        std::istringstream in(line);
        in >> record[0] >> record[1] >> record[2] >> record[3];
      }
      EXPECT_EQ(record[0], float(soup.positions[v].x()));
      EXPECT_EQ(record[2], float(soup.positions[v].z()));
      EXPECT_EQ(record[3], values[v]) << v;
    }
    const ReadResult back = read_mesh(path);
    EXPECT_EQ(back.soup.positions.size(), 7u);
    EXPECT_EQ(back.report.polygons_triangulated, 2u);
    EXPECT_EQ(back.soup.triangles.size(), 4u + 3u);
  }
}

}  // namespace
}  // namespace evenmesh
