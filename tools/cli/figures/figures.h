#pragma once
// The `evenmesh figures` modes (tools/cli/figures_command.cpp registers them): their arguments, and the
// helpers they share. One file per mode: progression.cpp, histogram.cpp, render.cpp, dual_lj.cpp, all.cpp;
// support.cpp holds the helpers and the view options.

#include "engine/apps/dual.h"
#include "engine/apps/lennard_jones.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/stats/edge_stats.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/repair_input.h"
#include "tools/plot/colormap.h"
#include "tools/plot/image.h"
#include "tools/plot/remesh_figures.h"
#include "tools/plot/render.h"
#include "tools/cli/validators.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace evenmesh::cli::figures {

namespace fs = std::filesystem;
using plot::Image;
using plot::Rgb;

/// Camera and look options shared by the render, dual-lj and all modes.
struct ViewArgs {
  std::string view = "30,20";
  std::string up = "y";
  std::string front;  // default: from up
  std::string size = "1000x800";
  std::string focus;
  double zoom = 1;
  int samples = 3;
  double wire_width = 1.0;
  bool no_wireframe = false;
  bool no_crop = false;
  std::string shading;  // default per mode
  int threads = 0;
};

struct ProgressionArgs {
  std::string log, output, report, title;
  double emin = std::nan(""), emax = std::nan("");
};

struct HistogramArgs {
  std::string mesh, output, report, reference, title;
  double emin = std::nan(""), emax = std::nan("");
  RelativeTo relative_to = RelativeTo::kAbsolute;
  int bins = 60;
};

struct RenderArgs {
  std::vector<std::string> meshes;
  std::string output;
  std::vector<std::string> captions;
  bool no_features = false;  // do not draw the files' feature edges
  ViewArgs view;
};

struct DualLjArgs {
  std::vector<std::string> meshes;
  std::string output;
  std::vector<std::string> captions;
  std::string bond = "mean-edge";  // or "lj-minimum", "none" or a number
  std::string range;               // "LO,HI"; default: the union of the meshes' ranges
  LennardJonesOptions lj;
  bool circumcenter = false;
  ViewArgs view;
};

/// A dual mesh ready to render (fans from each polygon's centroid; only the polygon sides drawn) and its
/// per-atom potential.
struct DualFigure {
  plot::RenderMesh render;
  LennardJonesResult lj;
  double factor = 1;  // primal units -> LJ units
  double finite_min = 0, finite_max = 0;
  std::size_t polygons = 0, hexagons = 0;
};

struct AllArgs {
  std::string input, remeshed, log, report, output;
  bool dual = false;
  ViewArgs view;
};

// Files, the report's interval and the output (support.cpp).
std::string read_text(const std::string& path, const char* what);
nlohmann::json read_json(const std::string& path);
double json_number(const nlohmann::json& j, std::initializer_list<const char*> keys, const std::string& path);
std::pair<double, double> report_interval(const nlohmann::json& j, const std::string& path);
std::string lower_extension(const std::string& path);
void check_output(const std::string& path, const char* extension);
void make_output_dir(const std::string& dir);
std::string stem(const std::string& path);
void wrote(const std::string& path);

// The view options and the panels (support.cpp).
Vec3 parse_axis(const std::string& s, const char* option);
std::vector<double> parse_numbers(const std::string& s, std::size_t count, const char* option, const char* form);
std::pair<int, int> parse_size(const std::string& s);
plot::ViewOptions view_options(const ViewArgs& a);
plot::RenderOptions render_options(const ViewArgs& a, plot::Shading default_shading);
void add_view_options(CLI::App* cmd, ViewArgs& a);
Image side_by_side(const std::vector<Image>& panels, const std::vector<std::string>& captions, int extra_right = 0);

// The modes, one file each.
plot::ProgressionInput progression_input(const ProgressionArgs& a);
void write_progression(const plot::ProgressionInput& in, const std::string& dir);
int run_progression(const ProgressionArgs& a);
std::pair<double, double> histogram_interval(const HistogramArgs& a, const TriangleSoup& soup);
void write_histogram(const TriangleSoup& soup, double emin, double emax, int bins, const std::string& title,
                     const std::string& output);
int run_histogram(const HistogramArgs& a);
plot::RenderMesh render_mesh_of(const TriangleSoup& soup);
plot::RenderMesh render_mesh_of(const ReadResult& read, bool features);
std::vector<Vec3> used_points(const std::vector<const plot::RenderMesh*>& meshes);
std::vector<Image> render_panels(const std::vector<const plot::RenderMesh*>& meshes, const ViewArgs& va,
                                 const plot::RenderOptions& options);
int run_render(const RenderArgs& a);
DualFigure dual_figure(const std::string& path, const DualLjArgs& a);
double percentile(const std::vector<double>& sorted, double q);
int run_dual_lj(const DualLjArgs& a);
int run_all(AllArgs& a);

}  // namespace evenmesh::cli::figures
