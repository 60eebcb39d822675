#pragma once
// Deterministic static conflict colouring of operations with read and write sets: the schedule under which
// conflicting work runs as colour classes, one class after the other, each class as a parallel loop.
// Design: docs/architecture.md, "Schedules".

#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

/// Operations in priority order (operation 0 first) with their write and read sets, stored as two CSR lists
/// of resource ids. Operation i has a write set W_i (resources, e.g. vertices, whose state it changes) and a
/// read set R_i (resources it only reads); i and j conflict when
///     W_i ∩ (W_j ∪ R_j) ≠ ∅   or   W_j ∩ R_i ≠ ∅,
/// i.e. one writes what the other reads or writes; two operations that only share read resources do not
/// conflict. A resource listed more than once, or in both sets of one operation, is allowed (a write wins).
/// Distinct objects may be used concurrently.
class ConflictOps {
 public:
  ConflictOps() = default;

  void reserve(std::size_t ops, std::size_t total_writes, std::size_t total_reads);
  void clear();

  /// Appends an operation after all earlier ones (lower priority); returns its index.
  std::uint32_t add(std::span<const std::uint32_t> writes, std::span<const std::uint32_t> reads);

  [[nodiscard]] std::size_t size() const { return write_offsets_.size() - 1; }
  [[nodiscard]] std::span<const std::uint32_t> writes(std::size_t op) const {
    return std::span<const std::uint32_t>(writes_).subspan(write_offsets_[op],
                                                           write_offsets_[op + 1] - write_offsets_[op]);
  }
  [[nodiscard]] std::span<const std::uint32_t> reads(std::size_t op) const {
    return std::span<const std::uint32_t>(reads_).subspan(read_offsets_[op], read_offsets_[op + 1] - read_offsets_[op]);
  }
  [[nodiscard]] std::size_t total_writes() const { return writes_.size(); }
  [[nodiscard]] std::size_t total_reads() const { return reads_.size(); }

 private:
  std::vector<std::size_t> write_offsets_{0};
  std::vector<std::uint32_t> writes_;
  std::vector<std::size_t> read_offsets_{0};
  std::vector<std::uint32_t> reads_;
};

/// How color_conflicts() picks a colour; either way no two conflicting operations share one.
///  * kOrderPreserving: colour(i) = 1 + max{colour(j) : j < i, j conflicts with i} (0 if no earlier
///    operation conflicts), the smallest colour larger than that of every earlier conflicting operation. Of
///    two conflicting operations the one earlier in priority order has the strictly lower colour, so running
///    the classes in order gives exactly the result of running all operations serially in priority order
///    (operations of one class commute). The number of colours is the length of the longest chain of
///    successively conflicting operations.
///  * kFirstFit: colour(i) = the smallest colour not used by any earlier conflicting operation (classical
///    greedy colouring). Usually fewer colours, but an operation may get a lower colour than an earlier
///    conflicting one and so run before it: the result is deterministic but not the serial priority order.
enum class ColoringRule {
  kOrderPreserving,  ///< conflicting operations run in priority order (default)
  kFirstFit,         ///< smallest colour unused by earlier conflicting operations
};

/// The result: a colour per operation and the colour classes, each listing its operations in ascending
/// index (= priority) order.
struct ColorClasses {
  std::vector<std::uint32_t> color;       ///< colour of each operation
  std::vector<std::uint32_t> offsets{0};  ///< class c is ops[offsets[c] .. offsets[c+1])
  std::vector<std::uint32_t> ops;         ///< operation indices grouped by colour

  [[nodiscard]] std::uint32_t num_colors() const { return std::uint32_t(offsets.size() - 1); }
  [[nodiscard]] std::span<const std::uint32_t> class_ops(std::uint32_t c) const {
    return std::span<const std::uint32_t>(ops).subspan(offsets[c], offsets[c + 1] - offsets[c]);
  }
};

/// Colours the operations by `rule` (ColoringRule), so that running the colour classes one after the other,
/// each class as a parallel loop, is race-free. Computed serially; the result depends only on the input,
/// never on thread counts. Every resource id must be < num_resources (checked; InternalError otherwise).
/// Operations with empty sets get colour 0. Re-entrant.
///
/// Complexity, with T = Σ_i (|W_i| + |R_i|), V = num_resources, C = number of colours: kOrderPreserving
/// O(T + V) time and O(V) memory (two integers per resource); kFirstFit O(T + V) while C <= 64 (two 64-bit
/// masks per resource), colours >= 64 being kept in per-resource overflow lists, O(T · C) in the worst case.
/// Building the classes adds O(ops + C).
[[nodiscard]] ColorClasses color_conflicts(const ConflictOps& ops, std::uint32_t num_resources,
                                           ColoringRule rule = ColoringRule::kOrderPreserving);

}  // namespace evenmesh
