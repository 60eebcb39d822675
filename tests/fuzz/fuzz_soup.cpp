// libFuzzer harness for soup -> mesh building and repair, without a reader in front: the bytes are decoded
// straight into a small soup whose vertices lie on a coarse grid (so coincident vertices, repeated and
// duplicate faces, crowded edges and pinched vertices come up all the time). Every soup must build or be
// refused with InputError, and its repair must build, under any weld tolerance and component limit.

#include "tests/fuzz/fuzz_support.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace evenmesh;
  if (size < 2) return 0;
  std::size_t at = 0;
  const auto next = [&]() -> std::uint8_t { return at < size ? data[at++] : 0; };
  const std::uint8_t header = next();
  const std::size_t num_vertices = std::size_t(header % 32) + 3;
  const std::uint8_t repair_byte = next();

  TriangleSoup soup;
  soup.positions.reserve(num_vertices);
  for (std::size_t v = 0; v < num_vertices; ++v) {
    const std::uint8_t x = next(), y = next(), z = next();
    soup.positions.push_back(Vec3(x % 8, y % 8, z % 8) * 0.5 + Vec3(0, 0, 1e-3 * double((x >> 3) & 7)));
  }
  while (at + 3 <= size && soup.triangles.size() < fuzz::kMaxSoupFaces) {
    const std::uint32_t a = data[at] % num_vertices, b = data[at + 1] % num_vertices, c = data[at + 2] % num_vertices;
    at += 3;
    soup.triangles.push_back(Triangle{a, b, c});
  }
  if (soup.triangles.empty()) return 0;

  fuzz::exercise_soup(soup);

  // The repair again, with the options the second byte chooses.
  RepairOptions options;
  options.weld_tolerance = (repair_byte & 3) == 0   ? -1.0
                           : (repair_byte & 3) == 1 ? 0.0
                                                    : 1e-3 * double(repair_byte >> 2);
  options.min_component_faces = (repair_byte >> 5) & 3;
  try {
    const RepairResult r = repair_soup(soup, options);
    fuzz::check_mesh(build_mesh(r.soup).mesh, "the repaired soup built an invalid mesh");
  } catch (const TopologyError& e) {
    fuzz::broken("the repaired soup does not build", e.what());
  } catch (const InputError&) {
  }
  return 0;
}
