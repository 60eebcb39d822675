#include "engine/schedule/coloring.h"

#include "engine/core/error.h"
#include "engine/core/types.h"

#include <algorithm>
#include <bit>
#include <limits>

namespace evenmesh {

void ConflictOps::reserve(std::size_t ops, std::size_t total_writes, std::size_t total_reads) {
  write_offsets_.reserve(ops + 1);
  read_offsets_.reserve(ops + 1);
  writes_.reserve(total_writes);
  reads_.reserve(total_reads);
}

void ConflictOps::clear() {
  write_offsets_.assign(1, 0);
  read_offsets_.assign(1, 0);
  writes_.clear();
  reads_.clear();
}

std::uint32_t ConflictOps::add(std::span<const std::uint32_t> writes, std::span<const std::uint32_t> reads) {
  EVENMESH_CHECK(size() < std::numeric_limits<std::uint32_t>::max(), "too many operations");
  writes_.insert(writes_.end(), writes.begin(), writes.end());
  reads_.insert(reads_.end(), reads.begin(), reads.end());
  write_offsets_.push_back(writes_.size());
  read_offsets_.push_back(reads_.size());
  return std::uint32_t(size() - 1);
}

namespace {

void check_ids(const ConflictOps& ops, std::uint32_t num_resources) {
  for (std::size_t i = 0; i < ops.size(); ++i) {
    for (std::uint32_t v : ops.writes(i)) EVENMESH_CHECK(v < num_resources, "write resource out of range");
    for (std::uint32_t v : ops.reads(i)) EVENMESH_CHECK(v < num_resources, "read resource out of range");
  }
}

// colour(i) = 1 + the largest colour of an earlier conflicting op. An earlier op j conflicts with i through a
// resource v when (v ∈ W_i and v ∈ W_j ∪ R_j) or (v ∈ R_i and v ∈ W_j), so it suffices to remember, per
// resource, the largest colour among its writers and among its readers so far.
void color_order_preserving(const ConflictOps& ops, std::uint32_t num_resources, std::vector<std::uint32_t>& color) {
  // Stored as colour + 1, so 0 means "no such operation yet".
  std::vector<std::uint32_t> max_writer(num_resources, 0), max_reader(num_resources, 0);
  for (std::size_t i = 0; i < ops.size(); ++i) {
    std::uint32_t c = 0;  // = 1 + max conflicting colour, in the +1 encoding: max over stored values
    for (std::uint32_t v : ops.writes(i)) c = std::max({c, max_writer[v], max_reader[v]});
    for (std::uint32_t v : ops.reads(i)) c = std::max(c, max_writer[v]);
    color[i] = c;
    // Every earlier writer or reader of a written resource has a lower colour, so this simply overwrites.
    for (std::uint32_t v : ops.writes(i)) max_writer[v] = c + 1;
    for (std::uint32_t v : ops.reads(i)) max_reader[v] = std::max(max_reader[v], c + 1);
  }
}

// Classical greedy colouring. Colours 0..63 of a resource's writers and readers are bit masks; the rare
// colours beyond are kept in per-resource linked lists in one pool.
class FirstFitState {
 public:
  explicit FirstFitState(std::uint32_t n)
      : write_mask_(n, 0), read_mask_(n, 0), write_head_(n, kInvalidIndex), read_head_(n, kInvalidIndex) {}

  std::uint32_t choose(std::span<const std::uint32_t> writes, std::span<const std::uint32_t> reads) {
    std::uint64_t used = 0;
    for (std::uint32_t v : writes) used |= write_mask_[v] | read_mask_[v];
    for (std::uint32_t v : reads) used |= write_mask_[v];
    if (used != ~std::uint64_t(0)) return std::uint32_t(std::countr_one(used));
    // All low colours are taken: stamp the overflow colours of the conflicting operations.
    ++stamp_;
    auto mark = [&](std::uint32_t head) {
      for (std::uint32_t n = head; n != kInvalidIndex; n = pool_[n].next) {
        const std::uint32_t k = pool_[n].color - 64;
        if (k >= stamps_.size()) stamps_.resize(std::size_t(k) + 1, 0);
        stamps_[k] = stamp_;
      }
    };
    for (std::uint32_t v : writes) {
      mark(write_head_[v]);
      mark(read_head_[v]);
    }
    for (std::uint32_t v : reads) mark(write_head_[v]);
    std::uint32_t k = 0;
    while (k < stamps_.size() && stamps_[k] == stamp_) ++k;
    return 64 + k;
  }

  void record(std::uint32_t c, std::span<const std::uint32_t> writes, std::span<const std::uint32_t> reads) {
    if (c < 64) {
      const std::uint64_t bit = std::uint64_t(1) << c;
      for (std::uint32_t v : writes) write_mask_[v] |= bit;
      for (std::uint32_t v : reads) read_mask_[v] |= bit;
      return;
    }
    for (std::uint32_t v : writes) push_unique(write_head_[v], c);
    for (std::uint32_t v : reads) push_unique(read_head_[v], c);
  }

 private:
  struct Node {
    std::uint32_t color, next;
  };
  void push_unique(std::uint32_t& head, std::uint32_t c) {
    for (std::uint32_t n = head; n != kInvalidIndex; n = pool_[n].next)
      if (pool_[n].color == c) return;  // readers may share a colour; keep each colour once
    pool_.push_back({c, head});
    head = std::uint32_t(pool_.size() - 1);
  }

  std::vector<std::uint64_t> write_mask_, read_mask_;
  std::vector<std::uint32_t> write_head_, read_head_;
  std::vector<Node> pool_;
  std::vector<std::uint64_t> stamps_;  // per overflow colour: the last choose() that saw it used
  std::uint64_t stamp_ = 0;
};

}  // namespace

ColorClasses color_conflicts(const ConflictOps& ops, std::uint32_t num_resources, ColoringRule rule) {
  check_ids(ops, num_resources);
  ColorClasses out;
  const std::size_t n = ops.size();
  out.color.assign(n, 0);
  if (rule == ColoringRule::kOrderPreserving) {
    color_order_preserving(ops, num_resources, out.color);
  } else {
    FirstFitState state(num_resources);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = state.choose(ops.writes(i), ops.reads(i));
      out.color[i] = c;
      state.record(c, ops.writes(i), ops.reads(i));
    }
  }
  // Counting sort by colour; a forward scan keeps each class in ascending operation order.
  const std::uint32_t colors = n == 0 ? 0 : *std::max_element(out.color.begin(), out.color.end()) + 1;
  out.offsets.assign(std::size_t(colors) + 1, 0);
  for (std::uint32_t c : out.color) ++out.offsets[c + 1];
  for (std::uint32_t c = 0; c < colors; ++c) out.offsets[c + 1] += out.offsets[c];
  out.ops.resize(n);
  std::vector<std::uint32_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i) out.ops[fill[out.color[i]]++] = std::uint32_t(i);
  return out;
}

}  // namespace evenmesh
