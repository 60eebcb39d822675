// libFuzzer harness for one mesh reader (EVENMESH_FUZZ_FORMAT: kObj, kPly, kOff or kStl). Every input must
// either parse or throw IoError (never crash, hang or allocate without bound); what parses is built and
// repaired (fuzz_support.h).

#include "engine/io/mesh_io.h"
#include "tests/fuzz/fuzz_support.h"

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace evenmesh;
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  ReadResult read;
  try {
    read = read_mesh_from_memory(bytes, MeshFormat::EVENMESH_FUZZ_FORMAT, "fuzz input");
  } catch (const IoError&) {
    return 0;
  }
  for (const auto& e : read.feature_edges)
    if (e[0] >= read.soup.positions.size() || e[1] >= read.soup.positions.size())
      fuzz::broken("reader", "a feature edge names a vertex out of range");
  for (const Triangle& t : read.soup.triangles)
    for (const std::uint32_t v : t)
      if (v >= read.soup.positions.size()) fuzz::broken("reader", "a face names a vertex out of range");
  fuzz::exercise_soup(read.soup);
  return 0;
}
