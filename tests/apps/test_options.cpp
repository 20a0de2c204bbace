// The CLI takes its defaults and choices from the library: registered on a CLI::App of their own, the
// options parsed from nothing give the library's default structs, and the format choices are the tables.
#include <gtest/gtest.h>

#include <sstream>

#include "commands.h"
#include "io/geotiff_writer.h"
#include "io/tin_io.h"
#include "io/vector_writer.h"
#include "options.h"
#include "render/render.h"

namespace tinopt::cli {
namespace {

// As CLI11 shows a default in --help.
template <class T>
std::string shown(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void parse_nothing(CLI::App& app) { app.parse(std::vector<std::string>{}); }

TEST(CliOptions, OptimizeDefaultsAreTheLibrarys) {
  CLI::App app;
  OptimizeArgs a;
  add_optimize_options(&app, a);
  parse_nothing(app);
  const OptimizeOptions o = to_optimize_options(a), d;
  EXPECT_EQ(o.strategy, d.strategy);
  EXPECT_EQ(o.energy.kind, d.energy.kind);
  EXPECT_EQ(o.energy.gamma, d.energy.gamma);
  EXPECT_EQ(o.rules.max_dihedral, d.rules.max_dihedral);  // bit for bit through degrees and back
  EXPECT_EQ(o.rules.terrain, d.rules.terrain);
  EXPECT_EQ(o.rules.min_thickness, d.rules.min_thickness);
  EXPECT_EQ(o.seed, d.seed);
  EXPECT_EQ(o.schedule, d.schedule);
  EXPECT_EQ(o.t0_factor, d.t0_factor);
  EXPECT_EQ(o.sweeps_per_level, d.sweeps_per_level);
  EXPECT_EQ(o.cooling, d.cooling);
  EXPECT_EQ(o.max_levels, d.max_levels);
  EXPECT_EQ(o.rel_tol, d.rel_tol);
  EXPECT_EQ(o.calm_levels, d.calm_levels);
  EXPECT_EQ(o.threads, d.threads);
  EXPECT_EQ(o.chains, d.chains);
  EXPECT_NE(o.random_swaps, d.random_swaps);  // on purpose (options.h): randomize needs a count
  EXPECT_EQ(app.get_option("--max-dihedral")->get_default_str(), "120");
  EXPECT_EQ(app.get_option("--gamma")->get_default_str(), shown(d.energy.gamma));
  EXPECT_EQ(app.get_option("--strategy")->get_default_str(), to_string(d.strategy));
}

TEST(CliOptions, PointAndContourDefaultsAreTheLibrarys) {
  CLI::App app;
  PointArgs p;
  ContourArgs c;
  add_point_options(&app, p);
  add_contour_options(&app, c);
  parse_nothing(app);
  const PointReadOptions r = to_read_options(p), dr;
  EXPECT_EQ(r.text.columns, dr.text.columns);
  EXPECT_EQ(r.las.classes, dr.las.classes);
  EXPECT_EQ(r.las.returns, dr.las.returns);
  EXPECT_EQ(r.las.keep_withheld, dr.las.keep_withheld);
  EXPECT_EQ(r.las.keep_noise, dr.las.keep_noise);
  EXPECT_EQ(r.raster.band, dr.raster.band);
  EXPECT_EQ(r.raster.stride, dr.raster.stride);
  EXPECT_EQ(r.crs, dr.crs);
  EXPECT_EQ(to_triangulate_options(p).duplicates, TriangulateOptions{}.duplicates);

  const ContourLevels l = to_contour_levels(c, false), dl;
  EXPECT_EQ(l.interval, dl.interval);
  EXPECT_EQ(l.offset, dl.offset);
  EXPECT_EQ(l.fixed, dl.fixed);
  const ContourWriteOptions w = to_contour_write_options(c), dw;
  EXPECT_EQ(w.elev_field, dw.elev_field);
  EXPECT_EQ(w.three_d, dw.three_d);
  EXPECT_EQ(w.index_every, dw.index_every);
  EXPECT_EQ(c.simplify, RunOptions{}.simplify);
  EXPECT_EQ(app.get_option("--duplicates")->get_default_str(), to_string(TriangulateOptions{}.duplicates));
}

// The commands' own options: run's formats and picture size, stats, render, rasterize.
TEST(CliOptions, CommandDefaultsAndFormatChoicesAreTheLibrarys) {
  CLI::App app;
  char arg0[] = "tinopt";
  char* argv[] = {arg0};
  add_stats_command(app);
  add_rasterize_command(app);
  add_render_command(app);
  add_run_command(app, 1, argv);
  const RunOptions d;
  CLI::App* run = app.get_subcommand("run");
  EXPECT_EQ(run->get_option("--tin-format")->get_default_str(), d.tin_format);
  EXPECT_EQ(run->get_option("--contour-format")->get_default_str(), d.contour_format);
  EXPECT_EQ(run->get_option("--image-size")->get_default_str(), shown(d.image_px));
  EXPECT_EQ(app.get_subcommand("stats")->get_option("--gamma")->get_default_str(), shown(EnergyParams{}.gamma));
  EXPECT_EQ(app.get_subcommand("render")->get_option("--size")->get_default_str(), shown(MapOptions{}.size_px));
  EXPECT_EQ(app.get_subcommand("rasterize")->get_option("--nodata")->get_default_str(),
            shown(GeoTiffOptions{}.nodata));

  // The choices CLI11 prints, "TEXT:{a,b,c}", are the tables' names in order.
  auto listed = [](const std::vector<std::string>& names) { return "TEXT:{" + join(names, ",", ",") + "}"; };
  EXPECT_EQ(run->get_option("--tin-format")->get_type_name(), listed(kTinFormats.names()));
  EXPECT_EQ(run->get_option("--contour-format")->get_type_name(), listed(kVectorFormats.names()));
  EXPECT_EQ(run->get_option("--strategy")->get_type_name(), listed(kStrategies.names()));
}

// Each format run offers writes through the path-based writers: its extension maps back to its row.
TEST(CliOptions, FormatTablesServeTheWriters) {
  for (const TinFileFormat& f : kTinFormats.rows) {
    EXPECT_EQ(&tin_file_format(std::string("t") + f.extension), &f) << f.name;
    if (f.format == TinFormat::OgrPolygons) {
      EXPECT_NO_THROW(vector_driver_for(std::string("t") + f.extension)) << f.name;
    }
  }
  for (const VectorFormat& f : kVectorFormats.rows) {
    EXPECT_EQ(vector_driver_for(std::string("c") + f.extensions[0]), f.driver) << f.name;
    EXPECT_EQ(vector_driver_for(std::string("c") + f.extensions[0], f.name), f.driver) << f.name;
  }
}

}  // namespace
}  // namespace tinopt::cli
