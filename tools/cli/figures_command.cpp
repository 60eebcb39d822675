// `evenmesh figures MODE ...`: the paper's figures as files a person can open (docs/figures.md).
//   progression LOG.csv -o DIR   Figs. 1/2: mean ± std of the edge length and the short / long counts per iteration
//   histogram MESH -o FILE.svg   Fig. 3: the edge-length histogram with emin and emax marked
//   render MESH [MESH...] -o FILE.png   Figs. 4-6: shaded renders with wireframe, several meshes side by side,
//                                       with the files' feature edges as red lines
//   dual-lj MESH [MESH...] -o FILE.png  Fig. 7: the dual mesh coloured by the per-atom Lennard-Jones potential
//   all --input IN --remeshed OUT --log LOG --report REP -o DIR   every one of them
// The charts are SVG (tools/plot/svg_chart.h), the renders PNG (tools/plot/render.h).
#include "tools/cli/commands.h"
#include "tools/cli/figures/figures.h"
#include "tools/cli/validators.h"

#include <memory>

namespace evenmesh::cli {

using namespace figures;

void register_figures(CLI::App& app, int& status) {
  CLI::App* figures = app.add_subcommand("figures",
                                         "The paper's figures: progression and histogram charts (SVG), "
                                         "renders and the dual's Lennard-Jones potential (PNG)");
  figures->require_subcommand(1);

  auto pa = std::make_shared<ProgressionArgs>();
  CLI::App* prog = figures->add_subcommand("progression",
                                           "Figs. 1/2: mean ± std edge length and short / long edge "
                                           "counts per iteration, from `evenmesh remesh --log`");
  prog->add_option("log", pa->log, "The CSV log of evenmesh remesh --log")->required();
  prog->add_option("-o,--output", pa->output,
                   "Output folder (created if missing): progression.svg, "
                   "progression-length.svg, progression-counts.svg")
      ->required();
  prog->add_option("--report", pa->report,
                   "The remesh report: the interval, and the post-processed result as the "
                   "last point");
  prog->add_option("--emin", pa->emin, "The interval's lower end (absolute), instead of / over the report's");
  prog->add_option("--emax", pa->emax, "The interval's upper end (absolute)");
  prog->add_option("--title", pa->title, "Chart title prefix (default: the input's name from the report)");
  prog->callback([pa, &status] { status = run_progression(*pa); });

  auto ha = std::make_shared<HistogramArgs>();
  CLI::App* hist = figures->add_subcommand("histogram",
                                           "Fig. 3: the edge-length histogram of a mesh with emin and "
                                           "emax marked (SVG)");
  hist->add_option("mesh", ha->mesh, "Mesh (.obj, .ply, .off, .stl)")->required();
  hist->add_option("-o,--output", ha->output, "Output .svg")->required();
  hist->add_option("--report", ha->report, "Take the (absolute) interval from this remesh report");
  hist->add_option("--emin", ha->emin, "Interval lower end (absolute unless --relative-to)");
  hist->add_option("--emax", ha->emax, "Interval upper end (absolute unless --relative-to)");
  hist->add_option("--relative-to", ha->relative_to,
                   "--emin/--emax are factors of the reference mesh's mean edge "
                   "length or bounding-box diagonal")
      ->transform(relative_to_choice());
  hist->add_option("--reference", ha->reference,
                   "The mesh --relative-to refers to (default: the histogram's mesh; "
                   "give the remesh input to match evenmesh remesh)");
  hist->add_option("--bins", ha->bins, "About this many bins (bin edges fall on emin and emax)")->capture_default_str();
  hist->add_option("--title", ha->title, "Chart title (default: the mesh's name)");
  hist->callback([ha, &status] { status = run_histogram(*ha); });

  auto ra = std::make_shared<RenderArgs>();
  CLI::App* rend = figures->add_subcommand("render",
                                           "Figs. 4-6: shaded render with wireframe (PNG); several meshes "
                                           "go side by side at the same scale");
  rend->add_option("meshes", ra->meshes, "One or more meshes (for example the input and the remeshed output)")
      ->required();
  rend->add_option("-o,--output", ra->output, "Output .png")->required();
  rend->add_option("--caption", ra->captions, "A caption under each panel, in order (repeat the option)");
  rend->add_flag("--no-features", ra->no_features,
                 "Do not draw the files' feature edges (OBJ 'l' lines, a PLY 'edge' "
                 "element, as remesh --write-features writes them), which are drawn as red lines otherwise");
  add_view_options(rend, ra->view);
  rend->callback([ra, &status] { status = run_render(*ra); });

  auto da = std::make_shared<DualLjArgs>();
  CLI::App* dual = figures->add_subcommand("dual-lj",
                                           "Fig. 7: the dual mesh coloured by the per-atom Lennard-Jones "
                                           "potential, with a colour bar (PNG)");
  dual->add_option("meshes", da->meshes, "One or more triangle meshes (2-manifold); their duals go side by side")
      ->required();
  dual->add_option("-o,--output", da->output, "Output .png")->required();
  dual->add_option("--caption", da->captions, "A name for each panel, in order (default: the file names)");
  dual->add_option("--bond", da->bond,
                   "Length scale: mean-edge (the mesh scaled to a mean edge of 2.25, as "
                   "`evenmesh dual`), lj-minimum (each dual's mean bond at 2^(1/6) sigma), "
                   "none (the file's units), or a mean bond length")
      ->capture_default_str();
  dual->add_option("--range", da->range,
                   "LOW,HIGH: the potentials at the ends of the colour bar (default: the "
                   "lowest and highest over all meshes)");
  dual->add_option("--epsilon", da->lj.epsilon, "Lennard-Jones well depth")->capture_default_str();
  dual->add_option("--sigma", da->lj.sigma, "Lennard-Jones sigma")->capture_default_str();
  dual->add_option("--cutoff", da->lj.cutoff, "Pairs closer than cutoff x sigma count")->capture_default_str();
  dual->add_flag("--circumcenter", da->circumcenter, "Dual vertices at circumcentres (default: centroids)");
  add_view_options(dual, da->view);
  dual->callback([da, &status] { status = run_dual_lj(*da); });

  auto aa = std::make_shared<AllArgs>();
  CLI::App* all = figures->add_subcommand("all",
                                          "Every figure for one remesh run: progression, histograms, renders "
                                          "(input, output, side by side) and optionally the dual");
  all->add_option("--input", aa->input, "The remesh input mesh")->required();
  all->add_option("--remeshed", aa->remeshed, "The remesh output mesh")->required();
  all->add_option("--log", aa->log, "The remesh --log CSV")->required();
  all->add_option("--report", aa->report, "The remesh --report JSON")->required();
  all->add_option("-o,--output", aa->output, "Output folder (created if missing)")->required();
  all->add_flag("--dual", aa->dual, "Also the dual Lennard-Jones figure (dual-lj.png)");
  add_view_options(all, aa->view);
  all->callback([aa, &status] { status = run_all(*aa); });
}

}  // namespace evenmesh::cli
