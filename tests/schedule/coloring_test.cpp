#include "engine/schedule/coloring.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace evenmesh {
namespace {

struct Op {
  std::vector<std::uint32_t> w, r;
};

bool intersects(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  for (auto x : a)
    if (std::find(b.begin(), b.end(), x) != b.end()) return true;
  return false;
}

// The definition, by brute force.
bool conflict(const Op& i, const Op& j) { return intersects(i.w, j.w) || intersects(i.w, j.r) || intersects(j.w, i.r); }

std::vector<Op> random_ops(std::uint32_t count, std::uint32_t resources, int max_w, int max_r, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> res(0, resources - 1);
  std::uniform_int_distribution<int> nw(0, max_w), nr(0, max_r);
  std::vector<Op> ops(count);
  for (auto& op : ops) {
    for (int k = nw(rng); k > 0; --k) op.w.push_back(res(rng));
    for (int k = nr(rng); k > 0; --k) op.r.push_back(res(rng));
  }
  return ops;
}

ConflictOps to_conflict_ops(const std::vector<Op>& ops) {
  ConflictOps out;
  for (const auto& op : ops) out.add(op.w, op.r);
  return out;
}

void expect_classes_consistent(const ColorClasses& cc, std::size_t n) {
  ASSERT_EQ(cc.color.size(), n);
  ASSERT_EQ(cc.ops.size(), n);
  std::vector<int> seen(n, 0);
  for (std::uint32_t c = 0; c < cc.num_colors(); ++c) {
    const auto members = cc.class_ops(c);
    EXPECT_FALSE(members.empty()) << "colour " << c << " is empty";
    EXPECT_TRUE(std::is_sorted(members.begin(), members.end())) << "class " << c << " not in priority order";
    for (auto op : members) {
      EXPECT_EQ(cc.color[op], c);
      ++seen[op];
    }
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "op " << i;
}

TEST(Coloring, OrderPreservingSeparatesConflictsAndKeepsPriority) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto ops = random_ops(400, 600, 6, 8, seed);
    const ColorClasses cc = color_conflicts(to_conflict_ops(ops), 600);
    expect_classes_consistent(cc, ops.size());
    for (std::size_t i = 0; i < ops.size(); ++i) {
      std::uint32_t expected = 0;  // 1 + the largest colour of an earlier conflicting op
      for (std::size_t j = 0; j < i; ++j) {
        if (!conflict(ops[i], ops[j])) continue;
        EXPECT_LT(cc.color[j], cc.color[i]) << "earlier conflicting op " << j << " must run before " << i;
        expected = std::max(expected, cc.color[j] + 1);
      }
      EXPECT_EQ(cc.color[i], expected) << "op " << i;
    }
  }
}

TEST(Coloring, FirstFitSeparatesConflictsWithSmallestColour) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto ops = random_ops(400, 600, 6, 8, seed);
    const ColorClasses cc = color_conflicts(to_conflict_ops(ops), 600, ColoringRule::kFirstFit);
    expect_classes_consistent(cc, ops.size());
    for (std::size_t i = 0; i < ops.size(); ++i) {
      std::set<std::uint32_t> used;
      for (std::size_t j = 0; j < i; ++j)
        if (conflict(ops[i], ops[j])) used.insert(cc.color[j]);
      std::uint32_t expected = 0;
      while (used.count(expected)) ++expected;
      EXPECT_EQ(cc.color[i], expected) << "op " << i;
      for (std::size_t j = 0; j < i; ++j) {
        if (conflict(ops[i], ops[j])) {
          EXPECT_NE(cc.color[i], cc.color[j]);
        }
      }
    }
  }
}

TEST(Coloring, FirstFitBeyondSixtyFourColours) {
  // 100 operations that all write resource 0 form a clique: colours 0..99; then readers of 0 must avoid all
  // of them, while readers of an unrelated resource take colour 0.
  ConflictOps ops;
  std::vector<Op> ref;
  for (std::uint32_t i = 0; i < 100; ++i) {
    const std::vector<std::uint32_t> w{0, 1 + i};
    ops.add(w, {});
    ref.push_back({w, {}});
  }
  const std::vector<std::uint32_t> r0{0}, r1{500};
  ops.add({}, r0);
  ops.add({}, r1);
  for (auto rule : {ColoringRule::kFirstFit, ColoringRule::kOrderPreserving}) {
    const ColorClasses cc = color_conflicts(ops, 1000, rule);
    for (std::uint32_t i = 0; i < 100; ++i) EXPECT_EQ(cc.color[i], i);
    EXPECT_EQ(cc.color[100], 100u);
    EXPECT_EQ(cc.color[101], 0u);
    expect_classes_consistent(cc, ops.size());
  }
  // A further writer of resource 0 conflicts with colours 0..100 (writers and the reader of 0), so first fit
  // must search the overflow colours past 64.
  ops.add(std::vector<std::uint32_t>{0}, {});
  const ColorClasses ff = color_conflicts(ops, 1000, ColoringRule::kFirstFit);
  EXPECT_EQ(ff.color.back(), 101u);
}

TEST(Coloring, ReadReadSharingStaysInOneClass) {
  // Ten ops all read vertex 7 and write disjoint vertices: no conflicts, one class.
  ConflictOps ops;
  for (std::uint32_t i = 0; i < 10; ++i) {
    const std::vector<std::uint32_t> w{100 + i}, r{7, 8};
    ops.add(w, r);
  }
  for (auto rule : {ColoringRule::kOrderPreserving, ColoringRule::kFirstFit}) {
    const ColorClasses cc = color_conflicts(ops, 200, rule);
    EXPECT_EQ(cc.num_colors(), 1u);
    EXPECT_EQ(cc.class_ops(0).size(), 10u);
  }
  // A writer of vertex 7 conflicts with all readers, and a later reader conflicts with the writer.
  ops.add(std::vector<std::uint32_t>{7}, {});
  ops.add(std::vector<std::uint32_t>{150}, std::vector<std::uint32_t>{7});
  const ColorClasses cc = color_conflicts(ops, 200);
  EXPECT_EQ(cc.color[10], 1u);
  EXPECT_EQ(cc.color[11], 2u);
  EXPECT_EQ(cc.num_colors(), 3u);
}

TEST(Coloring, OrderPreservingDiffersFromFirstFitWhereItMustAndEmptySetsGetZero) {
  // Chain: op0 writes {1}; op1 writes {1,2} (conflicts op0) -> colour 1; op2 writes {2} (conflicts op1 only).
  // First fit would give op2 colour 0 (before op1); order-preserving gives 2.
  ConflictOps ops;
  ops.add(std::vector<std::uint32_t>{1}, {});
  ops.add(std::vector<std::uint32_t>{1, 2}, {});
  ops.add(std::vector<std::uint32_t>{2}, {});
  ops.add({}, {});
  const ColorClasses op = color_conflicts(ops, 3);
  const ColorClasses ff = color_conflicts(ops, 3, ColoringRule::kFirstFit);
  EXPECT_EQ(op.color, (std::vector<std::uint32_t>{0, 1, 2, 0}));
  EXPECT_EQ(ff.color, (std::vector<std::uint32_t>{0, 1, 0, 0}));
  EXPECT_EQ(op.class_ops(0).size(), 2u);
  EXPECT_EQ(op.class_ops(0)[1], 3u);
}

TEST(Coloring, DeterministicAndThreadIndependent) {
  const auto ops = random_ops(3000, 2000, 10, 20, 42);
  const ConflictOps co = to_conflict_ops(ops);
  for (auto rule : {ColoringRule::kOrderPreserving, ColoringRule::kFirstFit}) {
    const ColorClasses a = run_with_threads(1, [&] { return color_conflicts(co, 2000, rule); });
    const ColorClasses b = run_with_threads(3, [&] { return color_conflicts(co, 2000, rule); });
    const ColorClasses c = color_conflicts(co, 2000, rule);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(a.ops, b.ops);
    EXPECT_EQ(a.offsets, b.offsets);
    EXPECT_EQ(a.color, c.color);
  }
}

TEST(Coloring, EmptyInputAndRangeCheck) {
  const ConflictOps empty;
  const ColorClasses cc = color_conflicts(empty, 0);
  EXPECT_EQ(cc.num_colors(), 0u);
  EXPECT_TRUE(cc.ops.empty());
  ConflictOps bad;
  bad.add(std::vector<std::uint32_t>{5}, {});
  EXPECT_THROW((void)color_conflicts(bad, 5), InternalError);
}

}  // namespace
}  // namespace evenmesh
