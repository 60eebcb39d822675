// Writing through a temporary file and a rename: failures throw IoError naming the path and leave neither
// a partial file nor a changed destination behind.

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "tests/support/files.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace evenmesh {
namespace {

namespace fs = std::filesystem;

class IoWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("evenmesh-io-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The names in the folder, sorted.
  [[nodiscard]] std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

using test::file_text;

/// Runs f, which must throw IoError whose message contains `text`.
template <class F>
void expect_io_error(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST_F(IoWrite, FileAtomicallyWritesAndReplaces) {
  const fs::path path = dir_ / "report.json";
  write_file_atomically(path, "first");
  EXPECT_EQ(file_text(path), "first");
  write_file_atomically(path, "");
  EXPECT_EQ(file_text(path), "");
  write_file_atomically(path, "again");
  write_file_atomically(path, std::string_view{});  // null data()
  EXPECT_EQ(file_text(path), "");
  std::string big(3 << 20, 'x');  // larger than the write buffer
  for (std::size_t i = 0; i < big.size(); i += 4097) big[i] = char('a' + i % 26);
  write_file_atomically(path, big);
  EXPECT_EQ(file_text(path), big);
  EXPECT_EQ(entries(), std::vector<std::string>{"report.json"});
}

TEST_F(IoWrite, RelativePathWithoutFolder) {
  const fs::path old = fs::current_path();
  fs::current_path(dir_);
  write_file_atomically("plain.txt", "abc");
  fs::current_path(old);
  EXPECT_EQ(file_text(dir_ / "plain.txt"), "abc");
}

TEST_F(IoWrite, MissingFolderThrowsAndCreatesNothing) {
  const fs::path path = dir_ / "no-such-folder" / "out.ply";
  expect_io_error([&] { write_mesh(path, test::icosphere(1)); }, path.string());
  expect_io_error([&] { write_file_atomically(path, "x"); }, path.string());
  EXPECT_FALSE(fs::exists(dir_ / "no-such-folder"));
  EXPECT_TRUE(entries().empty());
}

TEST_F(IoWrite, FolderThatIsAFileThrows) {
  write_file_atomically(dir_ / "file", "x");
  const fs::path path = dir_ / "file" / "out.obj";
  expect_io_error([&] { write_mesh(path, test::icosphere(1)); }, path.string());
  EXPECT_EQ(entries(), std::vector<std::string>{"file"});
}

TEST_F(IoWrite, DestinationThatIsAFolderThrowsAndLeavesNoTemporary) {
  fs::create_directories(dir_ / "taken.obj" / "inside");
  expect_io_error([&] { write_mesh(dir_ / "taken.obj", test::icosphere(1)); }, (dir_ / "taken.obj").string());
  EXPECT_EQ(entries(), std::vector<std::string>{"taken.obj"});
  EXPECT_TRUE(fs::is_directory(dir_ / "taken.obj" / "inside"));
}

TEST_F(IoWrite, FailureWhileStreamingLeavesTheOldFileUntouched) {
  // The bad index is in the last face, so the failure happens after the vertices have been written.
  TriangleSoup bad = test::icosphere(4);
  bad.triangles.back()[2] = static_cast<std::uint32_t>(bad.positions.size());
  TriangleSoup nan = test::icosphere(4);
  nan.positions.back().y() = std::numeric_limits<double>::quiet_NaN();
  for (const char* name : {"keep.obj", "keep.off", "keep.ply", "keep.stl"}) {
    for (const bool binary : {true, false}) {
      SCOPED_TRACE(std::string(name) + (binary ? " binary" : " ascii"));
      const fs::path path = dir_ / name;
      write_file_atomically(path, "original contents");
      WriteOptions options;
      options.binary = binary;
      expect_io_error([&] { write_mesh(path, bad, options); }, path.string() + ": face 5119 uses vertex 2562");
      expect_io_error([&] { write_mesh(path, nan, options); }, "NaN");
      EXPECT_EQ(file_text(path), "original contents");
      EXPECT_EQ(entries(), std::vector<std::string>{name});
      fs::remove(path);
    }
  }
}

TEST_F(IoWrite, CoordinatesBeyondFloatRangeFailForFloatFormats) {
  TriangleSoup soup = test::icosphere(0);
  soup.positions[3].x() = 1e300;
  expect_io_error([&] { write_mesh(dir_ / "big.ply", soup); }, "float range");
  expect_io_error([&] { write_mesh(dir_ / "big.stl", soup); }, "float range");
  write_mesh(dir_ / "big.obj", soup);  // doubles: fine
  EXPECT_EQ(read_mesh(dir_ / "big.obj").soup.positions[3].x(), 1e300);
  EXPECT_EQ(entries(), std::vector<std::string>{"big.obj"});
}

TEST_F(IoWrite, InvalidPolygonOffsetsThrowBeforeCreatingAFile) {
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.indices = {0, 1, 2};
  soup.offsets = {0, 4};
  expect_io_error([&] { write_mesh(dir_ / "p.obj", soup); }, "p.obj");
  soup.offsets = {1, 3};
  expect_io_error([&] { write_mesh(dir_ / "p.obj", soup); }, "p.obj");
  soup.offsets = {};
  expect_io_error([&] { write_mesh(dir_ / "p.obj", soup); }, "p.obj");
  EXPECT_TRUE(entries().empty());
}

TEST_F(IoWrite, VertexPropertiesAreValidated) {
  const TriangleSoup soup = test::icosphere(0);
  std::vector<float> values(soup.positions.size(), 1.0f);
  std::vector<float> short_values(soup.positions.size() - 1, 1.0f);
  WriteOptions options;
  options.vertex_properties = {{"quality", short_values}};
  expect_io_error([&] { write_mesh(dir_ / "v.ply", soup, options); }, "'quality' has 11 values for 12 vertices");
  options.vertex_properties = {{"has space", values}};
  expect_io_error([&] { write_mesh(dir_ / "v.ply", soup, options); }, "invalid vertex property name");
  options.vertex_properties = {{"x", values}};
  expect_io_error([&] { write_mesh(dir_ / "v.ply", soup, options); }, "duplicate");
  options.vertex_properties = {{"q", values}, {"q", values}};
  expect_io_error([&] { write_mesh(dir_ / "v.ply", soup, options); }, "duplicate");
  EXPECT_TRUE(entries().empty());
}

TEST_F(IoWrite, UnknownExtensionThrows) {
  expect_io_error([&] { write_mesh(dir_ / "mesh.3ds", test::icosphere(0)); }, "mesh.3ds");
  EXPECT_TRUE(entries().empty());
}

TEST_F(IoWrite, ReadingAFolderThrows) {
  fs::create_directories(dir_ / "folder.obj");
  expect_io_error([&] { read_mesh(dir_ / "folder.obj"); }, "folder.obj");
}

TEST_F(IoWrite, ConcurrentWritersToOneDestination) {
  // Each writer's file is complete; whichever rename comes last wins; no temporary is left behind.
  const fs::path path = dir_ / "shared.ply";
  std::vector<TriangleSoup> meshes;
  for (int t = 0; t < 4; ++t) meshes.push_back(test::grid(10 + t, 10));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) write_mesh(path, meshes[static_cast<std::size_t>(t)]);
    });
  for (auto& th : threads) th.join();
  const ReadResult back = read_mesh(path);
  const bool matches_one = std::any_of(meshes.begin(), meshes.end(), [&](const TriangleSoup& m) {
    return m.triangles == back.soup.triangles && m.positions.size() == back.soup.positions.size();
  });
  EXPECT_TRUE(matches_one);
  EXPECT_EQ(entries(), std::vector<std::string>{"shared.ply"});
}

}  // namespace
}  // namespace evenmesh
