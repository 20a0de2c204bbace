// tinopt stats TIN [--json]
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "core/energy.h"
#include "core/error.h"
#include "crs/frame.h"
#include "report/stats_json.h"
#include "io/tin_io.h"

namespace tinopt::cli {
namespace {

struct StatsArgs {
  std::string input;
  bool json = false;
  bool general = false;
  bool check = false;
  double gamma = EnergyParams{}.gamma;
};

void print_energies(const EnergyTable& e, double gamma, const DihedralHistogram& h) {
  std::printf("F^c   gamma 1   %.10g\n", e.Fc_g1);
  std::printf("F^c   gamma %-4g%.10g\n", gamma, e.Fc);
  std::printf("F^a   gamma 1   %.10g\n", e.Fa_g1);
  std::printf("F^a   gamma %-4g%.10g\n", gamma, e.Fa);
  std::printf("dihedral angles  %zu interior edges, %zu flat, max %.3g deg\n", h.interior_edges, h.flat, h.max_deg);
  for (std::size_t k = 0; k < h.counts.size(); ++k)
    std::printf("  %5g - %-5g deg %zu\n", h.edges_deg[k], h.edges_deg[k + 1], h.counts[k]);
}

void print_text(const std::string& path, const TinStats& s, const MetreAreas& m, const Validation& v) {
  std::printf("TIN              %s\n", path.c_str());
  std::printf("vertices         %zu\n", s.vertices);
  std::printf("faces            %zu\n", s.faces);
  std::printf("edges            %zu interior, %zu boundary\n", s.interior_edges, s.boundary_edges);
  std::printf("bbox x           %.17g .. %.17g\n", s.min.x, s.max.x);
  std::printf("bbox y           %.17g .. %.17g\n", s.min.y, s.max.y);
  std::printf("z                %.17g .. %.17g\n", s.min.z, s.max.z);
  std::printf("xy area          %.10g\n", s.xy_area);
  std::printf("surface area     %.10g\n", s.surface_area);
  if (m.converted) {  // the CRS's units are degrees or not metres: the true areas as well
    std::printf("xy area m2       %.10g (%s)\n", m.xy_area, m.method.c_str());
    std::printf("surface area m2  %.10g\n", m.surface_area);
  }
  std::printf("boundary loops   %zu (%zu component(s), %zu hole(s))\n", v.boundary_loops, v.components, v.holes);
  std::printf("valid            %s\n", v.ok ? "yes" : ("no (" + std::to_string(v.problem_count) + " problems)").c_str());
  for (const std::string& p : v.problems) std::printf("  - %s\n", p.c_str());
}

int run_stats(const StatsArgs& a) {
  const Tin tin = read_tin(a.input);
  const TinStats s = compute_stats(tin);
  const MetreAreas m = metre_areas(tin);
  const Validation v = validate(tin, {.terrain = !a.general, .require_single_boundary = false});
  const EnergyTable e = energy_table(tin, a.gamma);
  const DihedralHistogram h = dihedral_histogram(tin);
  if (a.json) {
    nlohmann::json j = to_json(s);
    j["file"] = a.input;
    j["crs"] = tin.crs;
    if (m.converted)  // xy_area / surface_area are in the CRS's units; these are square metres
      j["metres"] = to_json(m);
    j["validation"] = to_json(v);
    j["gamma"] = a.gamma;
    j["energies"] = to_json(e);
    j["dihedral_histogram"] = to_json(h);
    std::cout << j.dump(2) << "\n";
  } else {
    print_text(a.input, s, m, v);
    print_energies(e, a.gamma, h);
  }
  return a.check && !v.ok ? 2 : 0;
}

}  // namespace

void add_stats_command(CLI::App& app) {
  auto args = std::make_shared<StatsArgs>();
  CLI::App* cmd = app.add_subcommand("stats", "Sizes, extent, areas and validity of a TIN");
  cmd->add_option("tin", args->input, "TIN file (" + tin_extensions(true) + " LandXML)")->required();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--general", args->general, "A general 3D mesh: skip the terrain (upward, planar) checks");
  cmd->add_flag("--check", args->check, "Exit with status 2 when the TIN is not valid");
  cmd->add_option("--gamma", args->gamma, "Gamma for the F^c / F^a energies reported")->capture_default_str();
  cmd->callback([args] {
    if (const int rc = run_stats(*args); rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tinopt::cli
