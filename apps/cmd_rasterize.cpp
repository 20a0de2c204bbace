// tinopt rasterize TIN -o DEM.tif --res R [--bounds xmin,ymin,xmax,ymax]
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.h"
#include "commands.h"
#include "core/error.h"
#include "io/geotiff_writer.h"
#include "core/rasterize.h"
#include "core/number_list.h"
#include "io/tin_io.h"

namespace tinopt::cli {
namespace {

struct RasterizeArgs {
  std::string input;
  std::string output;
  double res = 0;
  std::string bounds;
  double nodata = GeoTiffOptions{}.nodata;
  bool overwrite = false;
  bool quiet = false;
};

// "xmin,ymin,xmax,ymax" as four numbers.
std::array<double, 4> parse_bounds(const std::string& text) {
  const std::vector<double> v = parse_number_list(text, "--bounds", 4, "xmin,ymin,xmax,ymax");
  return {v[0], v[1], v[2], v[3]};
}

void run_rasterize(const RasterizeArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  check_geotiff_path(a.output);
  check_output_path(a.output, a.overwrite);
  if (!(a.res > 0) || !std::isfinite(a.res)) throw Error("--res must be a positive number of CRS units per pixel");
  std::array<double, 4> bounds{};
  if (!a.bounds.empty()) bounds = parse_bounds(a.bounds);

  const Tin tin = read_tin(a.input);
  const RasterGrid grid = a.bounds.empty() ? raster_grid_for(tin, a.res)
                                           : raster_grid(bounds[0], bounds[1], bounds[2], bounds[3], a.res);
  const auto nodata = static_cast<float>(a.nodata);
  GeoTiffWriter tif(a.output, grid.width, grid.height, grid.geotransform(),
                    {.crs = tin.crs, .nodata = static_cast<double>(nodata), .overwrite = a.overwrite});
  RasterSummary summary;
  {
    TerminalProgress bar("Rasterising", a.quiet);
    summary = rasterize(
        tin, grid, nodata, GeoTiffWriter::kTile,
        [&](std::size_t row0, std::size_t rows, const float* values) { tif.write_rows(row0, rows, values); }, bar.fn());
  }
  tif.commit();
  if (!a.quiet) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr,
                 "tinopt: %zu x %zu raster at %.10g (x %.10g .. %.10g, y %.10g .. %.10g), %llu of %llu pixels inside "
                 "the TIN (%.1f %%), written to %s in %.2f s\n",
                 grid.width, grid.height, grid.res, grid.xmin, grid.xmax(), grid.ymin(), grid.ymax,
                 static_cast<unsigned long long>(summary.pixels_with_data), static_cast<unsigned long long>(summary.pixels),
                 100.0 * static_cast<double>(summary.pixels_with_data) / static_cast<double>(summary.pixels),
                 a.output.c_str(), s);
  }
}

}  // namespace

void add_rasterize_command(CLI::App& app) {
  auto a = std::make_shared<RasterizeArgs>();
  CLI::App* cmd = app.add_subcommand("rasterize", "Sample a TIN into a float32 GeoTIFF elevation raster");
  cmd->add_option("tin", a->input, "Input TIN (" + tin_extensions(true) + ")")->required();
  cmd->add_option("-o,--output", a->output, "Output GeoTIFF (.tif)")->required();
  cmd->add_option("--res", a->res, "Pixel size in CRS units (square pixels)")->required();
  cmd->add_option("--bounds", a->bounds,
                  "xmin,ymin,xmax,ymax of the raster (default: the TIN's extent snapped outward to multiples of --res)");
  cmd->add_option("--nodata", a->nodata, "Value of pixels outside the TIN")->capture_default_str();
  cmd->add_flag("--overwrite", a->overwrite, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->callback([a] { run_rasterize(*a); });
}

}  // namespace tinopt::cli
