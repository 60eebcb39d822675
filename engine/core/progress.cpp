#include "engine/core/progress.h"

namespace evenmesh {

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::kSetup:
      return "setup";
    case Stage::kStellar:
      return "stellar";
    case Stage::kValence:
      return "valence";
    case Stage::kSmoothing:
      return "smoothing";
    case Stage::kProjection:
      return "projection";
    case Stage::kIteration:
      return "iteration";
    case Stage::kPostConstrained:
      return "post-constrained";
    case Stage::kEnforce:
      return "enforce";
    case Stage::kPostFree:
      return "post-free";
    case Stage::kFit:
      return "fit";
    case Stage::kMetrics:
      return "metrics";
    case Stage::kDone:
      return "done";
  }
  return "unknown";
}

}  // namespace evenmesh
