#pragma once
// Exceptions and invariant checks. Bad input raises an exception derived from evenmesh::Error; broken
// internal invariants raise InternalError through EVENMESH_CHECK (always on) or EVENMESH_ASSERT (debug only).
// Parallel bodies must not throw across TBB boundaries they do not own: they record failures and the
// caller raises after the loop.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace evenmesh {

/// Base class of every exception the engine throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The caller passed something invalid (a parameter out of range, a mesh that is not a 2-manifold, ...).
class InputError : public Error {
 public:
  using Error::Error;
};

/// A mesh is not an oriented 2-manifold (non-manifold edges or vertices, a non-orientable surface):
/// repair_soup() (engine/mesh/repair.h) makes one that is.
class TopologyError : public InputError {
 public:
  using InputError::InputError;
};

/// A file could not be read or written. The message names the file and, for parse errors, the line or byte.
class IoError : public Error {
 public:
  using Error::Error;
};

/// The run was cancelled through the progress callback.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

/// A run crossed one of its budgets (RemeshOptions::max_vertices, max_memory_bytes): it stopped where it was
/// and returned nothing. The message names the budget, the stage and the figures; the fields give them to
/// callers that word their own message.
class BudgetExceeded : public Error {
 public:
  enum class Kind { kVertices, kMemory };
  BudgetExceeded(Kind kind, std::string stage, int iteration, std::size_t value, std::size_t limit);
  Kind kind;
  std::string stage;  ///< the stage after (or inside) which the budget was crossed, as stage_name() words it
  int iteration;      ///< 1-based outer iteration, 0 outside the iterations
  std::size_t value;  ///< vertices, or resident bytes
  std::size_t limit;
};

/// A broken internal invariant: a bug in evenmesh, never the user's fault.
class InternalError : public Error {
 public:
  using Error::Error;
};

[[noreturn]] void throw_internal_error(const char* condition, const char* file, int line, const std::string& what);

}  // namespace evenmesh

#define EVENMESH_CHECK(cond, what)                                                    \
  do {                                                                                \
    if (!(cond)) ::evenmesh::throw_internal_error(#cond, __FILE__, __LINE__, (what)); \
  } while (false)

#ifndef NDEBUG
#define EVENMESH_ASSERT(cond) EVENMESH_CHECK(cond, "assertion failed")
#else
#define EVENMESH_ASSERT(cond) ((void)0)
#endif
