// Remeshes a mesh with the installed engine, as in README.md's "Library use", and checks the interval
// contract: exit status 0 only if every output edge lies in [emin, emax].
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer IN OUT\n");
    return 2;
  }
  try {
    evenmesh::Mesh mesh = evenmesh::build_mesh(evenmesh::read_mesh(argv[1]).soup).mesh;
    const double mean = evenmesh::mean_edge_length(mesh);
    evenmesh::RemeshOptions options{.emin = 0.8 * mean, .emax = 1.2 * mean, .iterations = 10};
    int reports = 0;
    const evenmesh::RemeshResult result =
        evenmesh::remesh(std::move(mesh), options, [&](const evenmesh::ProgressEvent&) { return ++reports > 0; });
    evenmesh::write_mesh(argv[2], evenmesh::to_soup(result.mesh));
    const std::size_t bad = evenmesh::edge_length_stats(result.mesh, options.emin, options.emax).bad();
    std::printf("consumer: %u faces, %zu edges outside [%g, %g], %d progress reports\n", result.mesh.num_faces(), bad,
                options.emin, options.emax, reports);
    return bad == 0 && reports > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
