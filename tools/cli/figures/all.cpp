// `figures all`: every figure of a run (docs/figures.md).
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

int run_all(AllArgs& a) {
  (void)view_options(a.view);
  (void)parse_size(a.view.size);
  const plot::RenderOptions options = render_options(a.view, plot::Shading::kFlat);
  make_output_dir(a.output);
  const fs::path dir(a.output);

  ProgressionArgs pa;
  pa.log = a.log;
  pa.report = a.report;
  write_progression(progression_input(pa), a.output);

  const auto [emin, emax] = report_interval(read_json(a.report), a.report);
  const ReadResult in_read = read_mesh(a.input), out_read = read_mesh(a.remeshed);
  write_histogram(out_read.soup, emin, emax, 60, stem(a.remeshed), (dir / "histogram.svg").string());
  write_histogram(in_read.soup, emin, emax, 60, stem(a.input), (dir / "histogram-input.svg").string());

  // Feature edges the files carry (remesh --write-features) are drawn as feature lines.
  const plot::RenderMesh in_mesh = render_mesh_of(in_read, true), out_mesh = render_mesh_of(out_read, true);
  const std::vector<Image> panels = render_panels({&in_mesh, &out_mesh}, a.view, options);
  const std::string before = (dir / "render-input.png").string(), after = (dir / "render-remeshed.png").string(),
                    both = (dir / "render-compare.png").string();
  plot::write_png(before, panels[0]);
  wrote(before);
  plot::write_png(after, panels[1]);
  wrote(after);
  plot::write_png(both, side_by_side(panels, {"input", "remeshed"}));
  wrote(both);

  if (a.dual) {
    DualLjArgs da;
    da.meshes = {a.input, a.remeshed};
    da.captions = {"input", "remeshed"};
    da.output = (dir / "dual-lj.png").string();
    da.view = a.view;
    return run_dual_lj(da);
  }
  return kExitOk;
}

}  // namespace evenmesh::cli::figures
