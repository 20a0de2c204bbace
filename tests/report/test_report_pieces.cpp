// The small pieces behind `tinopt run`'s report: base64, the automatic interval, the TIN difference, the page.
#include <gtest/gtest.h>

#include <cmath>

#include "report/base64.h"
#include "contour/contour_interval.h"
#include "mesh_fixtures.h"
#include "report/report_html.h"
#include "report/stats_json.h"
#include "core/tin_diff.h"

namespace tinopt {
namespace {

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(AutoInterval, RoundAndTwentyToFortyLevels) {
  // Ranges over many decades and offsets, including awkward ones just above a round number.
  for (double range : {0.37, 1.0, 4.9, 7.0, 10.0, 12.5, 33.0, 99.9, 180.0, 456.0, 1001.0, 8848.0})
    for (double zmin : {-3.3, 0.0, 406.59, 1352.7}) {
      const double interval = auto_contour_interval(zmin, zmin + range);
      const double mantissa = interval / std::pow(10.0, std::floor(std::log10(interval) + 1e-12));
      EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 2.5) < 1e-9 ||
                  std::abs(mantissa - 5) < 1e-9)
          << "interval " << interval << " for range " << range;
      const double levels = std::floor((zmin + range) / interval) - std::ceil(zmin / interval) + 1;
      EXPECT_GE(levels, 20) << "range " << range << " zmin " << zmin << " interval " << interval;
      EXPECT_LE(levels, 40) << "range " << range << " zmin " << zmin << " interval " << interval;
    }
  EXPECT_EQ(auto_contour_interval(5, 5), 1);
}

// The unit square with z = 1 at (1,1): diagonal (0,0)-(1,1) gives z = min(x, y), the other diagonal
// z = max(0, x + y - 1). Their difference has max 1/2 (at the centre), mean 1/6 and mean square 1/24.
TEST(TinDifference, SwappedSquareMatchesTheIntegrals) {
  const std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}};
  const Tin a = test::make_tin(v, {{0, 1, 2}, {0, 2, 3}});
  const Tin b = test::make_tin(v, {{0, 1, 3}, {1, 2, 3}});
  Grid g;
  g.nx = g.ny = 1001;
  g.dx = g.dy = 1.0 / 1000;
  const TinDifference d = tin_difference(a, b, g, true);
  EXPECT_EQ(d.nodes, 1001u * 1001u);
  EXPECT_NEAR(d.max_abs, 0.5, 1e-12);
  EXPECT_NEAR(d.mean_abs, 1.0 / 6, 1e-3);
  EXPECT_NEAR(d.rms, std::sqrt(1.0 / 24), 1e-3);
  ASSERT_EQ(d.diff.size(), g.nx * g.ny);
  EXPECT_NEAR(d.diff[500 * 1001 + 500], -0.5, 1e-6);  // b - a at the centre
  const TinDifference same = tin_difference(a, a, g);
  EXPECT_EQ(same.max_abs, 0);
  EXPECT_EQ(same.changed, 0u);
  EXPECT_GT(d.changed, d.nodes / 2);
}

TEST(TinDifference, GridOverCoversTheBox) {
  const Tin tin = test::random_terrain(500, 3);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Vec3& v : tin.vertices) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const Grid g = grid_over(tin, 10000);
  EXPECT_NEAR(static_cast<double>(g.nx * g.ny), 10000, 1500);
  EXPECT_DOUBLE_EQ(g.dx, g.dy);
  // In x and in y: the first and last nodes inside the box, and less than one cell from its edges.
  const double gx1 = g.x0 + static_cast<double>(g.nx - 1) * g.dx, gy1 = g.y0 + static_cast<double>(g.ny - 1) * g.dy;
  EXPECT_GE(g.x0, x0);
  EXPECT_LT(g.x0 - x0, g.dx);
  EXPECT_LE(gx1, x1);
  EXPECT_LT(x1 - gx1, g.dx);
  EXPECT_GE(g.y0, y0);
  EXPECT_LT(g.y0 - y0, g.dy);
  EXPECT_LE(gy1, y1);
  EXPECT_LT(y1 - gy1, g.dy);
}

TEST(ReportHtml, TablesFromTheJsonAndImagesEmbedded) {
  nlohmann::json r;
  r["optimize"]["gamma"] = 4;
  r["optimize"]["energy"] = "c";
  r["optimize"]["strategy"] = "anneal";
  r["optimize"]["levels"] = 123;
  r["optimize"]["swaps"] = 4567;
  r["optimize"]["energies"]["before"] = {{"Fc_g1", 10.0}, {"Fc", 8.0}, {"Fa_g1", 20.0}, {"Fa", 16.0}};
  r["optimize"]["energies"]["after"] = {{"Fc_g1", 5.0}, {"Fc", 6.0}, {"Fa_g1", 15.0}, {"Fa", 12.0}};
  r["input"]["crs_name"] = "ETRS89 / UTM <32N>";
  ReportImages im;
  im.difference = "\x89PNG";
  const std::string html = report_html(r, im);
  EXPECT_NE(html.find("by simulated annealing"), std::string::npos);
  EXPECT_NE(html.find("-50.0 %"), std::string::npos);  // F^c at gamma 1 halved
  EXPECT_NE(html.find("-25.0 %"), std::string::npos);
  EXPECT_NE(html.find("4&#8201;567"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64," + base64_encode("\x89PNG")), std::string::npos);
  EXPECT_NE(html.find("UTM &lt;32N&gt;"), std::string::npos);  // escaped
  EXPECT_EQ(html.find("<32N>"), std::string::npos);
  EXPECT_EQ(html.rfind("</html>\n"), html.size() - 8);
  // How annealing started: a pilot's choice, or the best of several chains.
  r["optimize"]["pilot"] = {{"start", "hot"}, {"windows", 4}};
  EXPECT_NE(report_html(r, im).find("hot (pilot)"), std::string::npos);
  r["optimize"]["pilot"] = nullptr;
  r["optimize"]["chains"] = 3;
  EXPECT_NE(report_html(r, im).find("best of 3 chains"), std::string::npos);
  r["optimize"]["greedy_candidate"] = {{"F", 1.0}, {"kept", true}};
  EXPECT_NE(report_html(r, im).find("greedy (lowest F)"), std::string::npos);
}

// The optimiser's report names the pilot's choice, and gives null where no pilot ran.
TEST(StatsJson, PilotObjectNamesTheChoice) {
  OptimizeReport r;
  EXPECT_TRUE(to_json(r)["pilot"].is_null());
  r.pilot.windows = 4;
  r.pilot.energy_hot = 3, r.pilot.energy_cold = 2, r.pilot.energy_greedy = 1.5;
  r.pilot.start = PilotStart::Greedy;
  const nlohmann::json j = to_json(r)["pilot"];
  EXPECT_EQ(j["start"], "greedy");
  EXPECT_EQ(j["F_greedy"], 1.5);
  EXPECT_EQ(j["F_cold"], 2);
  r.pilot.start = PilotStart::Hot;
  EXPECT_EQ(to_json(r)["pilot"]["start"], "hot");
  EXPECT_TRUE(to_json(r)["greedy_candidate"].is_null());  // no greedy candidate ran
  r.greedy_candidate = r.greedy_kept = true;
  r.greedy_energy = 0.5;
  EXPECT_EQ(to_json(r)["greedy_candidate"]["F"], 0.5);
  EXPECT_EQ(to_json(r)["greedy_candidate"]["kept"], true);
}

}  // namespace
}  // namespace tinopt
