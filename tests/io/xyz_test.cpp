// XYZ atom files (engine/io/xyz.h): layout, exact coordinates, sanitised comment, refusals.
#include "engine/io/xyz.h"

#include "engine/core/error.h"

#include "tests/support/files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace evenmesh {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Xyz, CountCommentAndOneLinePerAtomWithExactCoordinates) {
  const std::vector<Vec3> atoms{Vec3(0, 0, 0), Vec3(1.0 / 3.0, -2.5e-7, 1e20), Vec3(-0.1, 0.2, 0.3)};
  const std::string text = format_xyz(atoms, "dual of\na mesh\r\n");
  ASSERT_EQ(text.back(), '\n');
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "3");
  EXPECT_EQ(lines[1], "dual of a mesh  ");  // line breaks become spaces: the layout stays 2 + n lines
  EXPECT_EQ(lines[2], "C 0 0 0");
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    std::istringstream in(lines[2 + i]);
    std::string element;
    double x = 0, y = 0, z = 0;
    in >> element >> x >> y >> z;
    EXPECT_EQ(element, "C");
    EXPECT_EQ(Vec3(x, y, z), atoms[i]) << lines[2 + i];  // shortest round-trip text: bit for bit
  }
}

TEST(Xyz, OtherElementAndNoAtoms) {
  EXPECT_EQ(format_xyz({}, "empty", "Si"), "0\nempty\n");
  const std::vector<Vec3> one{Vec3(1, 2, 3)};
  EXPECT_EQ(format_xyz(one, "", "Si"), "1\n\nSi 1 2 3\n");
}

TEST(Xyz, RefusesBadElementsAndNonFiniteCoordinates) {
  const std::vector<Vec3> one{Vec3(1, 2, 3)};
  EXPECT_THROW((void)format_xyz(one, "", ""), InputError);
  EXPECT_THROW((void)format_xyz(one, "", "C C"), InputError);
  const std::vector<Vec3> bad{Vec3(1, 2, 3), Vec3(0, std::nan(""), 0)};
  try {
    (void)format_xyz(bad, "");
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atom 1"), std::string::npos) << e.what();
  }
}

TEST(Xyz, WritesTheFileAtomically) {
  const test::ScratchDir scratch;
  const std::filesystem::path& dir = scratch.path();
  const std::vector<Vec3> atoms{Vec3(1, 2, 3), Vec3(4, 5, 6)};
  write_xyz(dir / "a.xyz", atoms, "two");
  std::ifstream in(dir / "a.xyz", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "2\ntwo\nC 1 2 3\nC 4 5 6\n");
  EXPECT_THROW(write_xyz(dir / "missing" / "a.xyz", atoms, "two"), IoError);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evenmesh
