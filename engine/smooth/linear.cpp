// Placeholder until the linear-system smoothers land: refuses to run.
#include "engine/smooth/linear.h"

#include "engine/core/error.h"

namespace evenmesh {

LinearSmoothingStats linear_smoothing(Mesh&, int, const SmoothingOptions&, SmoothingScratch&) {
  throw InputError("the linear-system smoothers are not available in this build");
}

}  // namespace evenmesh
