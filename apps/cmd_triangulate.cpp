// tinopt triangulate INPUT... -o OUT.{ply,obj,off}
#include <chrono>
#include <cstdio>

#include "atomic_file.h"
#include "commands.h"
#include "delaunay.h"
#include "point_reader.h"
#include "tin_io.h"

namespace tinopt::cli {
namespace {

struct TriangulateArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string duplicates = "mean";
  std::string columns;
  bool ascii = false;
  bool overwrite = false;
  bool quiet = false;
};

void run_triangulate(const TriangulateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  tin_format_from_path(a.output);  // fail on a bad extension before reading anything
  check_output_path(a.output, a.overwrite);
  PointReadOptions read_options;
  if (!a.columns.empty()) read_options.text.columns = parse_column_list(a.columns);
  TriangulateOptions tri_options;
  tri_options.duplicates = parse_duplicate_policy(a.duplicates);

  PointReadReport report;
  PointCloud cloud;
  {
    TerminalProgress bar("Reading points", a.quiet);
    cloud = read_points(a.inputs, read_options, &report, bar.fn());
  }
  TriangulateResult result;
  {
    TerminalProgress bar("Triangulating", a.quiet);
    result = triangulate(std::move(cloud.points), tri_options, bar.fn());
  }
  result.tin.crs = cloud.crs;
  write_tin(result.tin, a.output, {.ascii = a.ascii, .overwrite = a.overwrite});
  if (!a.quiet) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "tinopt: %zu points read from %zu file(s), %zu duplicates merged (%s); ", report.points,
                 report.files.size(), result.duplicates_merged, a.duplicates.c_str());
    std::fprintf(stderr, "TIN of %zu vertices, %zu triangles written to %s in %.2f s\n", result.tin.vertices.size(),
                 result.tin.triangles.size(), a.output.c_str(), s);
  }
}

}  // namespace

void add_triangulate_command(CLI::App& app) {
  auto args = std::make_shared<TriangulateArgs>();
  CLI::App* cmd = app.add_subcommand("triangulate", "Delaunay TIN of elevation points");
  cmd->add_option("inputs", args->inputs, "Point files (.xyz .txt .csv .pts)")->required();
  cmd->add_option("-o,--output", args->output, "Output TIN (.ply, .obj or .off)")->required();
  cmd->add_option("--duplicates", args->duplicates, "Points with the same XY: first|min|max|mean|error")
      ->check(CLI::IsMember({"first", "min", "max", "mean", "error"}))
      ->capture_default_str();
  cmd->add_option("--columns", args->columns, "1-based columns of x,y,z in text files, e.g. 2,3,4");
  cmd->add_flag("--ascii", args->ascii, "Write ASCII PLY instead of binary");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or summary on stderr");
  cmd->callback([args] { run_triangulate(*args); });
}

}  // namespace tinopt::cli
