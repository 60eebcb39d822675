#include "tools/cli/app.h"

#include "engine/core/error.h"
#include "tools/cli/commands.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <new>

namespace evenmesh::cli {

int run_cli(int argc, char** argv) {
  // `--threads N` above the core count runs N threads (oversubscribed), as a determinism check or a scaling
  // study asks; TBB would otherwise cap every arena at the cores and print a warning. Only the tool does
  // this: the library never changes process-wide settings. Runs with the default thread count are as before.
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, kMaxThreads);
  CLI::App app{"evenmesh " EVENMESH_VERSION ": parallel remeshing with every edge length inside [emin, emax]"};
  app.set_version_flag("--version", EVENMESH_VERSION);
  app.require_subcommand(1);
  int status = kExitOk;
  register_info(app, status);
  register_remesh(app, status);
  register_convert(app, status);
  register_dual(app, status);
  register_figures(app, status);
  register_subdivide(app, status);
  register_scaling(app, status);
  register_evaluate(app, status);
  register_repair(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const Error& e) {
    std::fprintf(stderr, "evenmesh: error: %s\n", e.what());
    return kExitError;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "evenmesh: error: out of memory\n");
    return kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evenmesh: internal error: %s\n", e.what());
    return kExitError;
  }
  return status;
}

}  // namespace evenmesh::cli
