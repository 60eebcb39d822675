#include "engine/core/error.h"

#include <utility>

namespace evenmesh {

namespace {

std::string budget_message(BudgetExceeded::Kind kind, const std::string& stage, int iteration, std::size_t value,
                           std::size_t limit) {
  const std::string it = "iteration " + std::to_string(iteration);
  const std::string where = stage == "iteration" ? it
                            : iteration > 0      ? "the " + stage + " stage of " + it
                                                 : "the " + stage + " stage";
  if (kind == BudgetExceeded::Kind::kVertices)
    return "vertex budget exceeded: " + std::to_string(value) + " vertices after " + where + ", budget " +
           std::to_string(limit);
  const auto mib = [](std::size_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; };
  return "memory budget exceeded: " + mib(value) + " resident after " + where + ", budget " + mib(limit);
}

}  // namespace

BudgetExceeded::BudgetExceeded(Kind kind_, std::string stage_, int iteration_, std::size_t value_, std::size_t limit_)
    : Error(budget_message(kind_, stage_, iteration_, value_, limit_)),
      kind(kind_),
      stage(std::move(stage_)),
      iteration(iteration_),
      value(value_),
      limit(limit_) {}

void throw_internal_error(const char* condition, const char* file, int line, const std::string& what) {
  throw InternalError("internal error: " + what + " (" + condition + ") at " + file + ":" + std::to_string(line));
}

}  // namespace evenmesh
