#include "engine/core/error.h"

namespace evenmesh {

void throw_internal_error(const char* condition, const char* file, int line, const std::string& what) {
  throw InternalError("internal error: " + what + " (" + condition + ") at " + file + ":" + std::to_string(line));
}

}  // namespace evenmesh
