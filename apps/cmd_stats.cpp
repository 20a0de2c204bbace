// tinopt stats TIN [--json]
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "error.h"
#include "stats_json.h"
#include "tin_io.h"

namespace tinopt::cli {
namespace {

struct StatsArgs {
  std::string input;
  bool json = false;
  bool general = false;
  bool check = false;
};

void print_text(const std::string& path, const TinStats& s, const Validation& v) {
  std::printf("TIN              %s\n", path.c_str());
  std::printf("vertices         %zu\n", s.vertices);
  std::printf("faces            %zu\n", s.faces);
  std::printf("edges            %zu interior, %zu boundary\n", s.interior_edges, s.boundary_edges);
  std::printf("bbox x           %.17g .. %.17g\n", s.min.x, s.max.x);
  std::printf("bbox y           %.17g .. %.17g\n", s.min.y, s.max.y);
  std::printf("z                %.17g .. %.17g\n", s.min.z, s.max.z);
  std::printf("xy area          %.10g\n", s.xy_area);
  std::printf("surface area     %.10g\n", s.surface_area);
  std::printf("boundary loops   %zu\n", v.boundary_loops);
  std::printf("valid            %s\n", v.ok ? "yes" : ("no (" + std::to_string(v.problem_count) + " problems)").c_str());
  for (const std::string& p : v.problems) std::printf("  - %s\n", p.c_str());
}

int run_stats(const StatsArgs& a) {
  const Tin tin = read_tin(a.input);
  const TinStats s = compute_stats(tin);
  const Validation v = validate(tin, {.terrain = !a.general, .require_single_boundary = false});
  if (a.json) {
    nlohmann::json j = to_json(s);
    j["file"] = a.input;
    j["crs"] = tin.crs;
    j["validation"] = to_json(v);
    std::cout << j.dump(2) << "\n";
  } else {
    print_text(a.input, s, v);
  }
  return a.check && !v.ok ? 2 : 0;
}

}  // namespace

void add_stats_command(CLI::App& app) {
  auto args = std::make_shared<StatsArgs>();
  CLI::App* cmd = app.add_subcommand("stats", "Sizes, extent, areas and validity of a TIN");
  cmd->add_option("tin", args->input, "TIN file (.ply, .obj or .off)")->required();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--general", args->general, "A general 3D mesh: skip the terrain (upward, planar) checks");
  cmd->add_flag("--check", args->check, "Exit with status 2 when the TIN is not valid");
  cmd->callback([args] {
    if (const int rc = run_stats(*args); rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tinopt::cli
