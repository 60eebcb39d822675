// Robustness: truncated and corrupted files either parse or throw IoError (never crash, never another
// exception, never an absurd allocation), and specific malformed files give messages that name the file and
// the line or byte. Run under the address/undefined sanitizers to catch out-of-bounds reads: every input is
// copied into a buffer of exactly its size.

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "tests/support/files.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace evenmesh {
namespace {

namespace fs = std::filesystem;

template <class T>
void put(std::string& s, T value, bool big_endian = false) {
  char b[sizeof value];
  std::memcpy(b, &value, sizeof value);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof value);
  s.append(b, sizeof value);
}

/// Parses `content` from a heap buffer of exactly its size. Returns "" on success, the IoError message on
/// failure, and records a test failure for anything else (or for a result that breaks the soup contract).
std::string try_parse(std::string_view content, MeshFormat format, std::string_view name) {
  const std::vector<std::byte> buffer(reinterpret_cast<const std::byte*>(content.data()),
                                      reinterpret_cast<const std::byte*>(content.data()) + content.size());
  try {
    const ReadResult r = read_mesh_from_memory(buffer, format, name);
    for (const Vec3& p : r.soup.positions)
      if (!p.allFinite()) ADD_FAILURE() << name << ": non-finite position accepted";
    for (const Triangle& t : r.soup.triangles)
      for (const std::uint32_t i : t)
        if (i >= r.soup.positions.size()) {
          ADD_FAILURE() << name << ": index " << i << " out of range accepted";
          return "";
        }
    return "";
  } catch (const IoError& e) {
    std::string message = e.what();
    if (message.empty()) ADD_FAILURE() << "empty IoError message";
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": unexpected exception " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    ADD_FAILURE() << name << ": unexpected non-standard exception";
  }
  return "";
}

using test::file_text;

struct Sample {
  std::string label;
  MeshFormat format;
  std::string bytes;
};

/// Valid files of every format and encoding: written by the writers, plus hand-made ones for the reader
/// paths the writers do not produce (tristrips, big endian, extra elements, polygons, CRLF).
std::vector<Sample> samples() {
  const fs::path dir = fs::temp_directory_path() / ("evenmesh-io-robust-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const TriangleSoup soup = test::icosphere(1);
  PolygonSoup poly;
  poly.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 2, 0}};
  poly.indices = {0, 1, 2, 3, 3, 2, 4};
  poly.offsets = {0, 4, 7};
  std::vector<Sample> out;
  for (const auto& [ext, binary] : std::vector<std::pair<std::string, bool>>{
           {"obj", false}, {"off", false}, {"ply", true}, {"ply", false}, {"stl", true}, {"stl", false}}) {
    const fs::path path = dir / ("s." + ext);
    WriteOptions options;
    options.binary = binary;
    std::vector<float> quality(soup.positions.size(), 0.25f);
    if (ext == "ply") options.vertex_properties = {{"quality", quality}};
    write_mesh(path, soup, options);
    out.push_back({ext + (binary ? " binary" : " ascii"), format_from_path(path), file_text(path)});
    options.vertex_properties.clear();
    write_mesh(path, poly, options);
    out.push_back({ext + (binary ? " binary polygons" : " ascii polygons"), format_from_path(path), file_text(path)});
  }
  fs::remove_all(dir);

  std::string strips =
      "ply\nformat binary_big_endian 1.0\ncomment strips\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nelement extra 2\n"
      "property list uchar short values\nproperty double w\nend_header\n";
  for (int i = 0; i < 6; ++i) put(strips, float(i % 2), true), put(strips, float(i / 2), true), put(strips, 0.0f, true);
  put(strips, std::int32_t{9}, true);
  for (const std::int32_t i : {0, 1, 2, 3, -1, 2, 3, 4, 5}) put(strips, i, true);
  for (int r = 0; r < 2; ++r)
    put(strips, std::uint8_t{2}, true), put(strips, std::int16_t{7}, true), put(strips, std::int16_t{-7}, true),
        put(strips, 1.5, true);
  out.push_back({"ply tristrips big endian", MeshFormat::kPly, strips});

  out.push_back({"ply ascii tristrips", MeshFormat::kPly,
                 "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty double x\r\nproperty double y\r\n"
                 "property double z\r\nelement tristrips 1\r\nproperty list int int vertex_indices\r\nend_header\r\n"
                 "0 0 0\r\n1 0 0\r\n0 1 0\r\n1 1 0\r\n5 0 1 2 -1 3\r\n"});
  out.push_back({"off crlf colours", MeshFormat::kOff,
                 "COFF\r\n# c\r\n4 2 0\r\n0 0 0 1 1 1 1\r\n1 0 0 1 1 1 1\r\n1 1 0 1 1 1 1\r\n0 1 0 1 1 1 1\r\n"
                 "4 0 1 2 3 255 0 0\r\n3 0 1 2\r\n"});
  out.push_back({"obj corner forms", MeshFormat::kObj,
                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 4//1\n"
                 "f -4 -3 -2 -1\ng x\nusemtl m\nf 1/1 2/1 3/1\n"});
  return out;
}

class IoRobustness : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { samples_ = new std::vector<Sample>(samples()); }
  static void TearDownTestSuite() {
    delete samples_;
    samples_ = nullptr;
  }
  static std::vector<Sample>* samples_;
};
std::vector<Sample>* IoRobustness::samples_ = nullptr;

TEST_F(IoRobustness, SamplesAreValid) {
  for (const Sample& s : *samples_) EXPECT_EQ(try_parse(s.bytes, s.format, s.label), "") << s.label;
}

TEST_F(IoRobustness, EveryTruncationParsesOrThrowsIoError) {
  for (const Sample& s : *samples_) {
    SCOPED_TRACE(s.label);
    std::vector<std::size_t> cuts;
    for (std::size_t i = 0; i < 16 && i < s.bytes.size(); ++i) cuts.push_back(i);  // inside the header
    for (std::size_t k = 1; k <= 50; ++k) cuts.push_back(s.bytes.size() * k / 51);
    for (std::size_t back = 1; back <= 4 && back <= s.bytes.size(); ++back) cuts.push_back(s.bytes.size() - back);
    std::size_t failures = 0;
    for (const std::size_t cut : cuts) {
      const std::string message = try_parse(std::string_view(s.bytes).substr(0, cut), s.format, "cut");
      if (!message.empty()) {
        ++failures;
        EXPECT_EQ(message.rfind("cut", 0), 0u) << message;  // names the file first
      }
    }
    // Most prefixes of a file with declared counts are not valid files. OBJ declares none: a prefix cut at a
    // line end is a valid smaller mesh.
    if (s.format != MeshFormat::kObj) {
      EXPECT_GT(failures, cuts.size() / 3);
    }
  }
}

TEST_F(IoRobustness, RandomCorruptionsParseOrThrowIoError) {
  std::mt19937 rng(12345);
  // Bytes that tend to reach interesting paths: digits and signs change numbers and counts, blanks and
  // newlines move tokens, 0xff makes huge binary counts and negative indices.
  const std::string interesting = std::string("0123456789-+. \n\r\t#eE/") + '\0' + "\x7f\xff\x80nN";
  for (const Sample& s : *samples_) {
    SCOPED_TRACE(s.label);
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = s.bytes;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !bytes.empty(); ++e) {
        const std::size_t at = rng() % bytes.size();
        const char c = (rng() % 2) ? static_cast<char>(rng() % 256) : interesting[rng() % interesting.size()];
        switch (rng() % 8) {
          case 0:
            bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), c);
            break;
          case 1:
            bytes.erase(at, 1);
            break;
          default:
            bytes[at] = c;
            break;
        }
      }
      try_parse(bytes, s.format, "corrupt");
    }
  }
}

// ---------------------------------------------------------------------------------------------- malformed

/// Expects an IoError whose message contains `expected`.
void expect_error(std::string_view content, MeshFormat format, std::string_view name, const std::string& expected) {
  const std::string message = try_parse(content, format, name);
  EXPECT_FALSE(message.empty()) << "accepted: " << expected;
  EXPECT_NE(message.find(expected), std::string::npos) << "message: " << message;
}

TEST(IoMalformed, Off) {
  constexpr auto kOff = MeshFormat::kOff;
  expect_error("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n", kOff, "bad.off",
               "bad.off:5: unexpected end of file: found 3 of 4 vertices");
  expect_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", kOff, "bad.off",
               "bad.off:6: unexpected end of file: found 1 of 2 faces");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", kOff, "bad.off",
               "bad.off:7: unexpected data after the last");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", kOff, "bad.off",
               "bad.off:6: face index 7 out of range (file has 3 vertices)");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", kOff, "bad.off", "bad.off:6: face index -1 out of range");
  expect_error("OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", kOff, "bad.off",
               "bad.off:3: non-finite coordinate 'nan'");
  expect_error("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", kOff, "bad.off",
               "bad.off:4: non-finite coordinate 'inf'");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e999\n3 0 1 2\n", kOff, "bad.off", "bad.off:5: non-finite");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 zz\n0 1 0\n3 0 1 2\n", kOff, "bad.off", "bad.off:4: invalid coordinate 'zz'");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 x\n", kOff, "bad.off", "bad.off:6: invalid vertex index 'x'");
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", kOff, "bad.off",
               "bad.off:6: face has 4 corners but only 3");
  expect_error("OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", kOff, "bad.off", "bad.off:3: expected 3 vertex coordinates");
  expect_error("OFX\n", kOff, "bad.off", "bad.off:1: expected an OFF header");
  expect_error("OFF\nthree 1 0\n", kOff, "bad.off", "bad.off:2: invalid vertex count 'three'");
  expect_error("OFF\n-3 1 0\n", kOff, "bad.off", "bad.off:2: invalid vertex count '-3'");
  // Huge counts in tiny files: a clear error, no huge allocation.
  expect_error("OFF\n400000000 400000000 0\n0 0 0\n", kOff, "bad.off",
               "bad.off:3: unexpected end of file: found 1 of 400000000 vertices");
  expect_error("OFF\n5000000000 1 0\n", kOff, "bad.off", "bad.off:2: too many vertices");
  expect_error("", kOff, "bad.off", "bad.off: empty file");
}

TEST(IoMalformed, Obj) {
  constexpr auto kObj = MeshFormat::kObj;
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_error(v3 + "f 1 2 9\n", kObj, "bad.obj", "bad.obj:4: face index 9 out of range (file has 3 vertices)");
  expect_error(v3 + "f 1 2 3\nf 3 2 40001\nf 1 2 3\n", kObj, "bad.obj", "bad.obj:5: face index 40001 out of range");
  expect_error(v3 + "f 0 1 2\n", kObj, "bad.obj", "bad.obj:4: face index 0 is invalid");
  expect_error(v3 + "f -4 -1 -2\n", kObj, "bad.obj", "bad.obj:4: relative face index -4 out of range (3 vertices");
  expect_error(v3 + "f 1 x 3\n", kObj, "bad.obj", "bad.obj:4: invalid vertex index 'x'");
  expect_error(v3 + "f 1/a 2 3\n", kObj, "bad.obj", "bad.obj:4: invalid face corner '1/a'");
  expect_error(v3 + "f 99999999999999999999 1 2\n", kObj, "bad.obj", "bad.obj:4: invalid vertex index");
  expect_error("v 0 0 0\nv nan 0 0\n", kObj, "bad.obj", "bad.obj:2: non-finite coordinate 'nan'");
  expect_error("v 0 0 0\nv 0 0 -inf\n", kObj, "bad.obj", "bad.obj:2: non-finite coordinate '-inf'");
  expect_error("v 0 0 0\nv 0 0 1.5.5\n", kObj, "bad.obj", "bad.obj:2: invalid coordinate '1.5.5'");
  expect_error("v 0 0\n", kObj, "bad.obj", "bad.obj:1: expected 3 coordinates");
  expect_error("v 0 0 0\n\x01\x02 3\n", kObj, "bad.obj", "bad.obj:2: unexpected '\\x01\\x02'");
}

TEST(IoMalformed, PlyAscii) {
  constexpr auto kPly = MeshFormat::kPly;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";  // 9 lines
  expect_error(header + "0 0 0\n1 0 0\n", kPly, "bad.ply", "bad.ply:11: unexpected end of file in element 'vertex'");
  expect_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", kPly, "bad.ply",
               "bad.ply:13: unexpected end of file in element 'face'");
  expect_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", kPly, "bad.ply",
               "bad.ply:13: face 0: index 3 out of range (file has 3 vertices)");
  expect_error(header + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", kPly, "bad.ply",
               "bad.ply:11: non-finite coordinate in vertex 1");
  expect_error(header + "0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n", kPly, "bad.ply",
               "bad.ply:12: non-finite coordinate in vertex 2");
  expect_error(header + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", kPly, "bad.ply",
               "bad.ply:13: value 300 out of range for type uchar");
  expect_error(header + "0 0 0\n1 0 0\n0 1 abc\n3 0 1 2\n", kPly, "bad.ply", "bad.ply:12: invalid number 'abc'");
  expect_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", kPly, "bad.ply", "bad.ply:13: invalid integer '2.5'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", kPly, "bad.ply",
               "bad.ply:4: unknown property type 'flaot'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", kPly,
               "bad.ply", "bad.ply:3: element 'vertex' has no property 'z'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", kPly, "bad.ply",
               "bad.ply: the header has no 'end_header' line");
  expect_error("ply\nformat utf8 1.0\nend_header\n", kPly, "bad.ply", "bad.ply:2: unknown PLY encoding 'utf8'");
  expect_error("ply\nelement vertex 0\nend_header\n", kPly, "bad.ply", "bad.ply:3: the header has no 'format' line");
  expect_error("ply\nformat ascii 1.0\nproperty float x\nend_header\n", kPly, "bad.ply",
               "bad.ply:3: 'property' before any 'element'");
  expect_error("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n", kPly,
               "bad.ply", "bad.ply: the header declares no 'vertex' element");
  expect_error("PLY\n", kPly, "bad.ply", "bad.ply: not a PLY file");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 5000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n",
      kPly, "bad.ply", "bad.ply:3: too many vertices");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 300000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n",
      kPly, "bad.ply", "bad.ply:8: unexpected end of file in element 'vertex'");  // the last token's line
}

std::string binary_header(std::uint64_t vertices, std::uint64_t faces, const char* list = "uchar int") {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list " + list + " vertex_indices\nend_header\n";
}

TEST(IoMalformed, PlyBinary) {
  constexpr auto kPly = MeshFormat::kPly;
  auto vertices = [](std::string& s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) put(s, float(i)), put(s, 0.0f), put(s, 1.0f);
  };
  {
    // A huge vertex count in a small file: the size check fails at once, with no allocation.
    std::string s = binary_header(100000000, 1);
    const std::size_t data = s.size();
    vertices(s, 3);
    expect_error(s, kPly, "big.ply",
                 "big.ply: byte " + std::to_string(data + 36) + ": unexpected end of file in element 'vertex'");
  }
  {
    // A huge face count: the walk stops at the end of the data.
    std::string s = binary_header(3, 4000000000ULL);
    vertices(s, 3);
    put(s, std::uint8_t{3}), put(s, std::int32_t{0}), put(s, std::int32_t{1}), put(s, std::int32_t{2});
    const std::size_t end = s.size();
    expect_error(s, kPly, "big.ply",
                 "big.ply: byte " + std::to_string(end) + ": unexpected end of file in element 'face'");
  }
  {
    std::string s = binary_header(3, 1);
    vertices(s, 3);
    const std::size_t face = s.size();
    put(s, std::uint8_t{3}), put(s, std::int32_t{0}), put(s, std::int32_t{1}), put(s, std::int32_t{7});
    expect_error(s, kPly, "bad.ply",
                 "bad.ply: byte " + std::to_string(face + 9) + ": face 0: index 7 out of range (file has 3 vertices)");
    s[face + 9] = '\xff', s[face + 10] = '\xff', s[face + 11] = '\xff', s[face + 12] = '\xff';
    expect_error(s, kPly, "bad.ply", "bad.ply: byte " + std::to_string(face + 9) + ": face 0: index -1 out of range");
    s.resize(s.size() - 2);
    expect_error(s, kPly, "bad.ply",
                 "bad.ply: byte " + std::to_string(face + 1) + ": unexpected end of file in element 'face'");
  }
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::string s = binary_header(3, 0);
    const std::size_t data = s.size();
    put(s, 0.0f), put(s, 0.0f), put(s, 0.0f), put(s, 1.0f), put(s, bad), put(s, 0.0f), put(s, 0.0f), put(s, 1.0f),
        put(s, 0.0f);
    expect_error(s, kPly, "nan.ply",
                 "nan.ply: byte " + std::to_string(data + 16) + ": non-finite coordinate in vertex 1");
  }
  {
    std::string s = binary_header(3, 1, "int int");
    vertices(s, 3);
    const std::size_t face = s.size();
    put(s, std::int32_t{-5});
    expect_error(s, kPly, "neg.ply", "neg.ply: byte " + std::to_string(face) + ": negative list length -5");
  }
  {
    // A generic-path element (a vertex with a list property) with a huge count.
    std::string s =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3000000000\nproperty float x\n"
        "property float y\nproperty float z\nproperty list uchar float extra\nend_header\n";
    const std::size_t data = s.size();
    put(s, 1.0f, true), put(s, 2.0f, true);
    expect_error(s, kPly, "gen.ply",
                 "gen.ply: byte " + std::to_string(data + 8) + ": unexpected end of file in element 'vertex'");
  }
  {
    // A skipped element with a huge count.
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
        "property float z\nelement junk 9223372036854775807\nproperty double w\nend_header\n";
    expect_error(s + "12345678", kPly, "junk.ply", "unexpected end of file in element 'junk'");
  }
}

TEST(IoMalformed, Stl) {
  constexpr auto kStl = MeshFormat::kStl;
  {
    std::string s(80, ' ');
    put(s, std::uint32_t{0xffffffff});
    s.append(16, '\0');
    expect_error(s, kStl, "bad.stl", "bad.stl: byte 80: binary STL header announces 4294967295 triangles");
  }
  {
    std::string s = "solid but binary";
    s.resize(80, ' ');
    put(s, std::uint32_t{2});
    s.append(60, '\0');
    expect_error(s, kStl, "bad.stl", "bad.stl: byte 80: binary STL header announces 2 triangles");
  }
  {
    std::string s(80, ' ');
    put(s, std::uint32_t{1});
    for (int i = 0; i < 12; ++i) put(s, i == 7 ? std::numeric_limits<float>::quiet_NaN() : 0.0f);
    put(s, std::uint16_t{0});
    expect_error(s, kStl, "nan.stl", "nan.stl: byte 112: non-finite coordinate in facet 0");
  }
  const std::string facet_start = "solid x\nfacet normal 0 0 1\nouter loop\n";
  expect_error(facet_start + "vertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n", kStl,
               "bad.stl", "bad.stl:5: non-finite coordinate 'nan'");
  expect_error(facet_start + "vertex 0 0 0\nvertex 1 0 0\n", kStl, "bad.stl",
               "bad.stl:5: unexpected end of file inside a facet");
  expect_error(facet_start + "vertex 0 0 0\nvertex 1 q 0\n", kStl, "bad.stl", "bad.stl:5: invalid number 'q'");
  expect_error(
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nfacets\n",
      kStl, "bad.stl", "bad.stl:9: expected 'facet' or 'endsolid', found 'facets'");
  expect_error("abc", kStl, "bad.stl", "bad.stl: too short for a binary STL");
}

TEST(IoMalformed, MessagesNameThePathForFiles) {
  const fs::path dir = fs::temp_directory_path() / ("evenmesh-io-malformed-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "broken.obj";
  write_file_atomically(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  try {
    read_mesh(path);
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":4: face index 4 out of range (file has 3 vertices)");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace evenmesh
