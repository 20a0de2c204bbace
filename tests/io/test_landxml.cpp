// LandXML surfaces: round trip, files in other tools' style, errors with line numbers, CLI use.
#include "io/landxml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <regex>
#include <set>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "core/error.h"
#include "mesh_fixtures.h"
#include "test_util.h"
#include "io/tin_formats.h"
#include "io/tin_io.h"
#include "triangulate/delaunay.h"

using namespace tinopt;

namespace {

// Quotes, an ampersand, a '<' and a line end: everything the attribute escaping must carry.
const char* const kCrs =
    "PROJCRS[\"ETRS89 / UTM zone 32N & <test>\",\n    BASEGEOGCRS[\"ETRS89\"],\n    ID[\"EPSG\",25832]]";

Tin sample_tin() {
  Tin tin = test::random_terrain(300, 7);
  Rng rng(3);
  for (Vec3& v : tin.vertices) {
    v.x += 512345.678901234;  // UTM-sized numbers with all their digits
    v.y += 5412345.123456789;
    v.z = rng.uniform(-50, 3000) + 1e-9 * rng.uniform(0, 1);
  }
  tin.vertices[0].z = -0.0;
  tin.vertices[1].z = 1e-300;
  tin.crs = kCrs;
  return tin;
}

Tin read_xml_text(const std::string& text, LandXmlInfo* info = nullptr, const std::string& name = "test.xml") {
  std::istringstream in(text);
  InputBuffer buffer(in, name);
  Tin tin;
  read_landxml(buffer, tin, info);
  build_neighbours(tin, name);
  return tin;
}

std::string error_of(const std::string& text) {
  try {
    read_xml_text(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// A surface in the style of Civil 3D exports, with a namespace prefix, CRLF line ends, ids from 100 with
// gaps, an invisible face whose extra corner (id 150) no visible face uses, comments and entities.
const char* const kCivil =
    "\xEF\xBB\xBF<?xml version=\"1.0\" encoding=\"UTF-8\"?>\r\n"
    "<!-- exported by a CAD package -->\r\n"
    "<lx:LandXML xmlns:lx=\"http://www.landxml.org/schema/LandXML-1.2\" version=\"1.2\" date=\"2024-01-02\" time=\"10:11:12\">\r\n"
    "  <lx:Units><lx:Metric areaUnit=\"squareMeter\" linearUnit=\"meter\" volumeUnit=\"cubicMeter\"/></lx:Units>\r\n"
    "  <lx:CoordinateSystem desc=\"x\" ogcWktCode='LOCAL_CS[&quot;site &amp; grid&quot;,UNIT[&quot;metre&quot;,1]]'/>\r\n"
    "  <lx:Surfaces>\r\n"
    "    <lx:Surface name=\"EG &lt;existing&gt;\" desc=\"\">\r\n"
    "      <lx:SourceData/>\r\n"
    "      <lx:Definition surfType=\"TIN\" elevMax=\"12.5\" elevMin=\"10\">\r\n"
    "        <lx:Pnts>\r\n"
    "          <lx:P id=\"100\">5000.5 1000.25 10</lx:P>\r\n"
    "          <lx:P id=\"104\">5000.5 1010.25 11</lx:P>\r\n"
    "          <!-- a gap in the ids -->\r\n"
    "          <lx:P id=\"230\">5010.5 1010.25 12.5</lx:P>\r\n"
    "          <lx:P id=\"101\">  5010.5\r\n 1000.25   10.5 </lx:P>\r\n"
    "          <lx:P id=\"150\">4990 1005 9</lx:P>\r\n"
    "        </lx:Pnts>\r\n"
    "        <lx:Faces>\r\n"
    "          <lx:F n=\"0 2 0\">100 104 230</lx:F>\r\n"
    "          <lx:F>100 230 101</lx:F>\r\n"
    "          <lx:F i=\"1\">104 100 150</lx:F>\r\n"
    "        </lx:Faces>\r\n"
    "      </lx:Definition>\r\n"
    "    </lx:Surface>\r\n"
    "    <lx:Surface name=\"second\"><lx:Definition surfType=\"TIN\"><lx:Pnts><lx:P id=\"1\">0 0 0</lx:P></lx:Pnts></lx:Definition></lx:Surface>\r\n"
    "  </lx:Surfaces>\r\n"
    "</lx:LandXML>\r\n";

}  // namespace

TEST(LandXml, RoundTripIsBitIdentical) {
  test::TempDir tmp;
  const Tin tin = sample_tin();
  const std::string path = tmp / "ground.xml";
  write_tin(tin, path);
  const Tin back = read_tin(path);
  ASSERT_EQ(back.vertices.size(), tin.vertices.size());
  for (std::size_t i = 0; i < tin.vertices.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.vertices[i].x), std::bit_cast<std::uint64_t>(tin.vertices[i].x)) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.vertices[i].y), std::bit_cast<std::uint64_t>(tin.vertices[i].y)) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.vertices[i].z), std::bit_cast<std::uint64_t>(tin.vertices[i].z)) << i;
  }
  EXPECT_EQ(back.triangles, tin.triangles);
  EXPECT_EQ(back.crs, tin.crs);
  EXPECT_EQ(back.neighbours.size(), back.triangles.size());

  // The document: LandXML 1.2, metric (the CRS is in metres), the file's stem as surface name, and the
  // first point as "northing easting elevation" with id 1.
  const std::string text = test::read_file(path);
  EXPECT_NE(text.find("<LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\""), std::string::npos);
  EXPECT_NE(text.find("version=\"1.2\""), std::string::npos);
  EXPECT_NE(text.find("<Metric areaUnit=\"squareMeter\" linearUnit=\"meter\" volumeUnit=\"cubicMeter\""), std::string::npos);
  EXPECT_NE(text.find("<Surface name=\"ground\">"), std::string::npos);
  EXPECT_NE(text.find("<Definition surfType=\"TIN\">"), std::string::npos);
  EXPECT_NE(text.find("&quot;ETRS89 / UTM zone 32N &amp; &lt;test&gt;&quot;,&#10;"), std::string::npos);
  const std::size_t p1 = text.find("<P id=\"1\">");
  ASSERT_NE(p1, std::string::npos);
  std::istringstream first(text.substr(p1 + 10, text.find('<', p1 + 10) - p1 - 10));
  double n, e, z;
  first >> n >> e >> z;
  EXPECT_EQ(n, tin.vertices[0].y);
  EXPECT_EQ(e, tin.vertices[0].x);
  const Triangle& t0 = tin.triangles[0];
  EXPECT_NE(text.find("<F>" + std::to_string(t0[0] + 1) + " " + std::to_string(t0[1] + 1) + " " +
                      std::to_string(t0[2] + 1) + "</F>"),
            std::string::npos);
}

// The numbers of each <PntList3D> inside elements whose start tag matches `tag`, as (northing, easting, z).
std::vector<std::vector<Vec3>> point_lists(const std::string& xml, const std::string& tag) {
  std::vector<std::vector<Vec3>> out;
  const std::regex re("<" + tag + "[^>]*><PntList3D>([^<]*)</PntList3D>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    std::istringstream in((*it)[1].str());
    std::vector<Vec3> pts;
    for (Vec3 p; in >> p.x >> p.y >> p.z;) pts.push_back(p);
    out.push_back(pts);
  }
  return out;
}

TEST(LandXml, ConstrainedTinKeepsItsBreaklinesAndBoundaryInSourceData) {
  Rng rng(5);
  std::vector<Vec3> pts;
  for (int i = 0; i < 1500; ++i) {
    const double x = rng.uniform(0, 100), y = rng.uniform(0, 100);
    pts.push_back({x, y, 0.1 * x + 0.05 * y});
  }
  Constraints c;
  c.boundary.push_back({{{5, 5, 0}, {95, 5, 0}, {95, 95, 0}, {5, 95, 0}}, false, "site"});
  c.boundary.push_back({{{40, 40, 0}, {40, 60, 0}, {60, 60, 0}, {60, 40, 0}}, false, "pond"});
  c.breaklines.push_back({{{10, 10, 7}, {30, 20, 9}, {90, 30, 12}}, true, "kerb"});
  const TriangulateResult r = triangulate(pts, c);
  ASSERT_EQ(r.breakline_vertices.size(), 1u);
  test::TempDir tmp;
  const std::string path = tmp / "site.xml";
  write_tin(r.tin, path, {.source = {.breaklines = r.breakline_vertices, .boundary = true}});
  const std::string xml = test::read_file(path);
  ASSERT_NE(xml.find("<SourceData>"), std::string::npos);
  EXPECT_LT(xml.find("<SourceData>"), xml.find("<Definition"));  // LandXML 1.2: SourceData, then Definition

  const auto outer = point_lists(xml, "Boundary [^>]*bndType=\"outer\""), voids = point_lists(xml, "Boundary [^>]*bndType=\"void\"");
  ASSERT_EQ(outer.size(), 1u);
  ASSERT_EQ(voids.size(), 1u);
  for (const auto* ring : {&outer[0], &voids[0]}) {
    ASSERT_GE(ring->size(), 5u);
    EXPECT_EQ(ring->front(), ring->back());  // closed
  }
  for (const Vec3& p : outer[0])  // northing easting: on the square's sides
    EXPECT_TRUE(p.x == 5 || p.x == 95 || p.y == 5 || p.y == 95) << p.y << " " << p.x;
  for (const Vec3& p : voids[0]) EXPECT_TRUE(p.x == 40 || p.x == 60 || p.y == 40 || p.y == 60) << p.y << " " << p.x;

  const auto lines = point_lists(xml, "Breakline");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].size(), r.breakline_vertices[0].size());
  EXPECT_EQ(lines[0].front(), (Vec3{10, 10, 7}));
  EXPECT_EQ(lines[0].back(), (Vec3{30, 90, 12}));
  std::set<std::pair<Index, Index>> edges;  // every step of the breakline is a TIN edge
  for (const Triangle& t : r.tin.triangles)
    for (Index i = 0; i < 3; ++i) edges.insert(std::minmax(t[i], t[(i + 1) % 3]));
  for (std::size_t i = 0; i + 1 < r.breakline_vertices[0].size(); ++i)
    EXPECT_TRUE(edges.count(std::minmax(r.breakline_vertices[0][i], r.breakline_vertices[0][i + 1])));

  const Tin back = read_tin(path);  // the reader takes the faces and passes the source data over
  EXPECT_EQ(back.vertices, r.tin.vertices);
  EXPECT_EQ(back.triangles, r.tin.triangles);
  write_tin(r.tin, tmp / "plain.xml");
  EXPECT_EQ(test::read_file(tmp / "plain.xml").find("<SourceData>"), std::string::npos);
}

TEST(LandXml, StreamWriteNamesTheSurfaceAndHonoursSourceDateEpoch) {
  Tin tin = sample_tin();
  tin.crs.clear();
  setenv("SOURCE_DATE_EPOCH", "86400", 1);  // 1970-01-02 00:00:00 UTC
  std::ostringstream out;
  write_tin(tin, out, TinFormat::LandXml);
  unsetenv("SOURCE_DATE_EPOCH");
  const std::string text = out.str();
  EXPECT_NE(text.find("date=\"1970-01-02\" time=\"00:00:00\""), std::string::npos);
  EXPECT_NE(text.find("<Surface name=\"TIN\">"), std::string::npos);
  EXPECT_EQ(text.find("CoordinateSystem"), std::string::npos);  // no CRS, no element
  std::ostringstream named;
  write_tin(tin, named, TinFormat::LandXml, {.name = "EG & final"});
  EXPECT_NE(named.str().find("<Surface name=\"EG &amp; final\">"), std::string::npos);
  EXPECT_EQ(read_xml_text(text).crs, "");
}

TEST(LandXml, FeetCrsGivesImperialUnitsAndEpsgCode) {
  Tin tin = sample_tin();
  tin.crs =
      "PROJCS[\"NAD83 / New York Long Island (ftUS)\",GEOGCS[\"NAD83\",DATUM[\"North_American_Datum_1983\","
      "SPHEROID[\"GRS 1980\",6378137,298.257222101]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],"
      "PROJECTION[\"Lambert_Conformal_Conic_2SP\"],PARAMETER[\"latitude_of_origin\",40.1666666666667],"
      "PARAMETER[\"central_meridian\",-74],PARAMETER[\"standard_parallel_1\",41.0333333333333],"
      "PARAMETER[\"standard_parallel_2\",40.6666666666667],PARAMETER[\"false_easting\",984250],"
      "PARAMETER[\"false_northing\",0],UNIT[\"US survey foot\",0.304800609601219],AUTHORITY[\"EPSG\",\"2263\"]]";
  std::ostringstream out;
  write_tin(tin, out, TinFormat::LandXml);
  EXPECT_NE(out.str().find("<Imperial areaUnit=\"squareFoot\" linearUnit=\"USSurveyFoot\""), std::string::npos);
  EXPECT_NE(out.str().find("epsgCode=\"2263\""), std::string::npos);
  EXPECT_EQ(read_xml_text(out.str()).crs, tin.crs);  // the WKT wins over the code
}

TEST(LandXml, ReadsCivil3dStyleFile) {
  LandXmlInfo info;
  const Tin tin = read_xml_text(kCivil, &info);
  // Points in file order without the unused one (id 150); x = easting, y = northing.
  ASSERT_EQ(tin.vertices.size(), 4u);
  EXPECT_EQ(tin.vertices[0], (Vec3{1000.25, 5000.5, 10}));
  EXPECT_EQ(tin.vertices[1], (Vec3{1010.25, 5000.5, 11}));
  EXPECT_EQ(tin.vertices[2], (Vec3{1010.25, 5010.5, 12.5}));
  EXPECT_EQ(tin.vertices[3], (Vec3{1000.25, 5010.5, 10.5}));
  // 100 104 230 and 100 230 101 are counter-clockwise in x (easting), y (northing): kept as they are.
  ASSERT_EQ(tin.triangles.size(), 2u);
  EXPECT_EQ(tin.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(tin.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(tin.neighbours[0][1], 1);  // they share the diagonal 0-2
  EXPECT_EQ(tin.crs, "LOCAL_CS[\"site & grid\",UNIT[\"metre\",1]]");
  EXPECT_EQ(info.surface_name, "EG <existing>");
  EXPECT_EQ(info.linear_unit, "meter");
  EXPECT_EQ(info.surfaces, 1u);  // the second surface is not read
  EXPECT_EQ(info.invisible_faces, 1u);
  EXPECT_EQ(info.unused_points, 1u);
  EXPECT_FALSE(info.reversed);
}

TEST(LandXml, ClockwiseFacesAreReversedAndGridSurfacesSkipped) {
  const std::string text =
      "<LandXML><Surfaces>"
      "<Surface name=\"g\"><Definition surfType=\"grid\"><Pnts><P id=\"1\">0 0 0</P></Pnts></Definition></Surface>\n"
      "<Surface name=\"t\"><Definition surfType=\"tin\"><Pnts>\n"
      "<P id=\"7\">0 0 1</P><P id=\"8\">10 0 2</P><P id=\"9\">0 10 3</P>\n"  // (x, y) = (0,0), (0,10), (10,0)
      "</Pnts><Faces><F>7 8 9</F></Faces></Definition></Surface></Surfaces></LandXML>";
  LandXmlInfo info;
  const Tin tin = read_xml_text(text, &info);
  EXPECT_EQ(info.surface_name, "t");
  EXPECT_EQ(info.skipped_surfaces, 1u);
  EXPECT_TRUE(info.reversed);  // 7 8 9 runs clockwise in x, y
  ASSERT_EQ(tin.triangles.size(), 1u);
  EXPECT_EQ(tin.triangles[0], (Triangle{0, 2, 1}));
}

TEST(LandXml, EpsgCodeAloneBecomesWkt) {
  const std::string text =
      "<LandXML><CoordinateSystem epsgCode=\"25832\"/><Surfaces><Surface><Definition surfType=\"TIN\"><Pnts>"
      "<P id=\"1\">0 0 1</P><P id=\"2\">0 10 2</P><P id=\"3\">10 0 3</P></Pnts>"
      "<Faces><F>1 2 3</F></Faces></Definition></Surface></Surfaces></LandXML>";
  const Tin tin = read_xml_text(text);
  EXPECT_NE(tin.crs.find("UTM zone 32N"), std::string::npos) << tin.crs;
  EXPECT_NE(tin.crs.find("25832"), std::string::npos) << tin.crs;
}

TEST(LandXml, ErrorsNameTheFileAndLine) {
  const std::string head = "<LandXML>\n<Surfaces><Surface><Definition surfType=\"TIN\">\n<Pnts>\n";
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0 1</P>\n<P id=\"2\">0 1 1</P>\n<P id=\"3\">1 0 1</P>\n</Pnts><Faces>\n"
                            "<F>1 2 3</F>\n<F>1 3 4</F>\n</Faces></Definition></Surface></Surfaces></LandXML>\n"),
            "test.xml:9: face refers to point id 4, which no <P> before it defines");
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0 1</P>\n<P id=\"2\">0 abc 1</P>\n"),
            "test.xml:5: bad point 2: bad coordinate (northing easting elevation), found '0 abc 1'");
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0</P>\n"),
            "test.xml:4: bad point 1: expected three coordinates (northing easting elevation), found '0 0'");
  EXPECT_EQ(error_of(head + "<P id=\"x1\">0 0 0</P>\n"), "test.xml:4: bad point id 'x1' (expected an integer)");
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0 0</P>\n\n<P id=\"1\">1 1 1</P>\n"), "test.xml:6: duplicate point id 1");
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0 0</P></Pnts><Faces>\n<F>1 1 a</F>"),
            "test.xml:5: bad face corner 'a' (expected a point id)");
  EXPECT_EQ(error_of(head + "<P id=\"1\">0 0 0</P>\n<P id=\"2\">0 0 0"),
            "test.xml:5: unexpected end of file inside <Surface>");
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<Other>\n</Other>\n"),
            "test.xml: no LandXML <Surface> found (not a LandXML surface file?)");
  EXPECT_EQ(error_of("<LandXML>\n<Surfaces><Surface name=\"a\"><Definition surfType=\"TIN\"><Pnts>\n<P id=\"1\">0 0 0</P>\n"),
            "test.xml:3: unexpected end of file inside <Surface> 'a'");
  EXPECT_EQ(error_of("<LandXML>\n<CoordinateSystem ogcWktCode=\"a &bogus; b\"/>"),
            "test.xml:2: unknown XML entity '&bogus;'");
}

// Ceiling (landxml.cpp kMaxMarkup): one tag, element text or CDATA section runs to at most 1 MiB, however
// many lines it spans; CDATA outside points and faces is not kept, so many small ones are fine.
TEST(LandXml, MarkupOverOneMebibyteFails) {
  std::string lines;
  while (lines.size() <= (1u << 20)) lines += std::string(99, 'a') + "\n";
  const std::string head = "<LandXML>\n<Surfaces><Surface name=\"s\"><Definition surfType=\"TIN\"><Pnts>\n";
  EXPECT_THAT(error_of("<LandXML>\n<Surface name=\"" + lines + "\">"),
              ::testing::MatchesRegex("test\\.xml:[0-9]+: XML tag longer than 1048576 bytes"));
  EXPECT_THAT(error_of(head + "<P id=\"1\">" + lines + "</P>"),
              ::testing::MatchesRegex("test\\.xml:[0-9]+: XML element text longer than 1048576 bytes"));
  EXPECT_THAT(error_of(head + "<P id=\"1\"><![CDATA[" + lines + "]]></P>"),
              ::testing::MatchesRegex("test\\.xml:[0-9]+: XML CDATA section longer than 1048576 bytes"));
  std::string cdata;
  while (cdata.size() <= (2u << 20)) cdata += "<![CDATA[" + std::string(1000, 'c') + "]]>\n";
  const Tin tin = read_xml_text("<LandXML>\n" + cdata + "<Surfaces><Surface name=\"s\"><Definition surfType=\"TIN\">"
                                "<Pnts><P id=\"1\">0 0 0</P><P id=\"2\">0 1 0</P><P id=\"3\">1 1 0</P></Pnts>"
                                "<Faces><F>1 2 3</F></Faces></Definition></Surface></Surfaces></LandXML>\n");
  EXPECT_EQ(tin.vertices.size(), 3u);
}

TEST(LandXml, PolygonFormatsAreWriteOnly) {
  EXPECT_EQ(tin_format_from_path("a/b.XML"), TinFormat::LandXml);
  EXPECT_EQ(tin_format_from_path("t.gpkg"), TinFormat::OgrPolygons);
  EXPECT_EQ(tin_format_from_path("t.shp"), TinFormat::OgrPolygons);
  EXPECT_EQ(tin_format_from_path("t.fgb"), TinFormat::OgrPolygons);
  EXPECT_EQ(tin_format_from_path("t.geojson"), TinFormat::OgrPolygons);
  try {
    read_tin("x/t.gpkg");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "x/t.gpkg: write-only format, use .ply/.obj/.off/.xml");
  }
  std::ostringstream out;
  EXPECT_THROW(write_tin(sample_tin(), out, TinFormat::OgrPolygons), Error);
}

TEST(LandXml, CliTriangulatesStatsAndOptimizes) {
  test::TempDir tmp;
  const std::string road = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";
  const std::string xml = tmp / "road.xml", ply = tmp / "road.ply";
  auto r = test::run_tinopt("triangulate -q '" + road + "' -o '" + xml + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("triangulate -q '" + road + "' -o '" + ply + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const Tin a = read_tin(xml), b = read_tin(ply);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  r = test::run_tinopt("stats --check '" + xml + "'", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("faces            " + std::to_string(b.triangles.size())), std::string::npos) << r.out;
  r = test::run_tinopt("optimize -q --strategy greedy '" + xml + "' -o '" + (tmp / "opt.xml") + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_tin(tmp / "opt.xml").vertices, b.vertices);
}
