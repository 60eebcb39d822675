// `evenmesh convert IN OUT [--ascii]`: change a mesh's file format (the soup is copied as read: no repairs).
#include "engine/io/mesh_io.h"
#include "tools/cli/commands.h"

#include <cstdio>
#include <string>

namespace evenmesh::cli {

void register_convert(CLI::App& app, int& status) {
  struct Args {
    std::string input, output;
    bool ascii = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a mesh file to another format (from the output extension)");
  cmd->add_option("input", a->input, "Input mesh")->required();
  cmd->add_option("output", a->output, "Output mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_flag("--ascii", a->ascii, "ASCII PLY/STL instead of binary");
  cmd->callback([a, &status] {
    (void)format_from_path(a->output);
    const ReadResult read = read_mesh(a->input);
    WriteOptions options;
    options.binary = !a->ascii;
    write_mesh(a->output, read.soup, options);
    std::fprintf(stderr, "evenmesh: wrote %s (%zu vertices, %zu triangles)\n", a->output.c_str(),
                 read.soup.positions.size(), read.soup.triangles.size());
    status = kExitOk;
  });
}

}  // namespace evenmesh::cli
