// `evenmesh subdivide IN -o OUT --min-faces N`: 1-to-4 midpoint subdivision until the mesh has at least N faces
// (or exactly --levels L times), to make large benchmark inputs from real scans. The surface does not move.
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/mesh/subdivide.h"
#include "tools/cli/app.h"
#include "tools/cli/commands.h"
#include "tools/cli/process_info.h"
#include "tools/cli/validators.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace evenmesh::cli {
namespace {

struct SubdivideArgs {
  std::string input, output;
  double min_faces = -1;  // a double so that 1.6e7 is accepted
  int levels = -1;
  int threads = 0;
  bool quiet = false;
};

int run_subdivide(const SubdivideArgs& args) {
  if ((args.min_faces < 0) == (args.levels < 0)) throw InputError("give exactly one of --min-faces and --levels");
  (void)format_from_path(args.output);
  const auto t_total = Clock::now();
  auto t = Clock::now();
  Mesh mesh = [&] {
    const ReadResult read = read_mesh(args.input);
    return build_mesh(read.soup, {}, args.input).mesh;
  }();
  const double t_read = seconds_since(t);
  const std::size_t v0 = mesh.num_vertices(), f0 = mesh.num_faces();

  t = Clock::now();
  int levels = 0;
  run_with_threads(args.threads, [&] {
    if (args.levels >= 0) {
      for (; levels < args.levels; ++levels) mesh = subdivide(mesh);
    } else {
      mesh = subdivide_to(mesh, std::size_t(args.min_faces), &levels);
    }
  });
  const double t_subdivide = seconds_since(t);

  t = Clock::now();
  const auto corners = mesh.corner_vertices();  // compact: the corner array is the index buffer
  write_mesh(args.output, mesh.positions(),
             std::span<const Triangle>(reinterpret_cast<const Triangle*>(corners.data()), corners.size() / 3));
  const double t_write = seconds_since(t);

  if (!args.quiet) {
    std::printf("%s: %zu vertices, %zu faces\n", args.input.c_str(), v0, f0);
    std::printf("subdivided %d time%s (1-to-4 midpoint): %u vertices, %u faces\n", levels, levels == 1 ? "" : "s",
                mesh.num_vertices(), mesh.num_faces());
    std::printf("wrote %s\n", args.output.c_str());
    std::printf("time: read+build %.2fs, subdivide %.2fs, write %.2fs, total %.2fs (cpu %.2fs); peak RSS %.1f MiB\n",
                t_read, t_subdivide, t_write, seconds_since(t_total), cpu_seconds(),
                double(peak_rss_bytes()) / (1024.0 * 1024.0));
  }
  return kExitOk;
}

}  // namespace

void register_subdivide(CLI::App& app, int& status) {
  auto a = std::make_shared<SubdivideArgs>();
  CLI::App* cmd = app.add_subcommand("subdivide", "1-to-4 midpoint subdivision (to make large inputs)");
  cmd->add_option("input", a->input, "Input mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("-o,--output", a->output, "Output mesh; format from the extension")->required();
  cmd->add_option("--min-faces", a->min_faces, "Subdivide until the mesh has at least this many faces")
      ->check(at_least(0));
  cmd->add_option("--levels", a->levels, "Subdivide exactly this many times instead")->check(at_least(0));
  cmd->add_option("-t,--threads", a->threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing");
  cmd->callback([a, &status] { status = run_subdivide(*a); });
}

}  // namespace evenmesh::cli
