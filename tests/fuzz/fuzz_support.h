#pragma once
// What every fuzz harness checks once a soup is in hand: building it either succeeds with a valid mesh or
// throws InputError, and its repair always builds (repair_soup()'s contract, engine/mesh/repair.h). A broken
// contract aborts, which libFuzzer reports as a crash with the input that caused it.

#include "engine/core/error.h"
#include "engine/mesh/build.h"
#include "engine/mesh/repair.h"
#include "engine/mesh/soup.h"
#include "engine/mesh/validate.h"

#include <cstdio>
#include <cstdlib>

namespace evenmesh::fuzz {

/// Soups above this many faces are only read, not built: a harness must stay at thousands of runs a second.
inline constexpr std::size_t kMaxBuiltFaces = 4096;
/// The most faces fuzz_soup decodes from one input.
inline constexpr std::size_t kMaxSoupFaces = 256;

[[noreturn]] inline void broken(const char* what, const char* detail) {
  std::fprintf(stderr, "fuzz: %s: %s\n", what, detail);
  std::abort();
}

inline void check_mesh(const Mesh& mesh, const char* what) {
  const ValidationReport r = validate(mesh);
  if (!r.ok()) broken(what, r.to_string().c_str());
}

inline void exercise_soup(const TriangleSoup& soup) {
  if (soup.triangles.size() > kMaxBuiltFaces) return;
  try {
    check_mesh(build_mesh(soup).mesh, "build_mesh gave an invalid mesh");
  } catch (const InputError&) {
    // refused with a message: the expected outcome for a non-manifold soup
  }
  RepairResult repaired;
  try {
    repaired = repair_soup(soup);
  } catch (const InputError&) {
    return;  // nothing usable left (every face degenerate, ...)
  }
  try {
    check_mesh(build_mesh(repaired.soup).mesh, "the repaired soup built an invalid mesh");
  } catch (const Error& e) {
    broken("the repaired soup does not build", e.what());
  }
}

}  // namespace evenmesh::fuzz
