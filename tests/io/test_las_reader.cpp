// Tests of the LAS reader: hand-built files of every version and point format, filters, CRS records,
// one test per corruption, LAZ without its VLR, the shared sample files and the CLI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "crs/crs.h"
#include "core/error.h"
#include "crs/las_crs.h"
#include "io/las_reader.h"
#include "io/point_reader.h"
#include "test_util.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using tinopt::LasReadOptions;
using tinopt::LasReadStats;
using tinopt::LasReturns;
using tinopt::PointCloud;
using tinopt::Vec3;
using tinopt::test::TempDir;

// ---- A small LAS writer, independent of the reader: every field put at its offset from the spec. ----

struct TestPoint {
  std::int32_t x = 0, y = 0, z = 0;
  int cls = 1;
  int ret = 1, of = 1;  // return number, number of returns
  bool withheld = false;
};

struct TestVlr {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::string data;
};

struct TestLas {
  int minor = 2;
  int format = 1;
  int extra_bytes = 0;  // appended to each record (the reader must skip them)
  int format_byte_bits = 0;  // OR-ed into the format byte (LAZ bits)
  std::uint16_t global_encoding = 0;
  Vec3 scale{0.01, 0.01, 0.01}, offset{0, 0, 0};
  std::vector<TestVlr> vlrs, evlrs;
  std::vector<TestPoint> points;
  bool legacy_count_zero = false;               // 1.4: only the 64-bit count is set
  std::int64_t legacy_count_override = -1;      // >= 0: write this legacy count instead
};

constexpr int kMinLength[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

template <class T>
void put(std::string& b, std::size_t at, T v) {
  if (b.size() < at + sizeof v) b.resize(at + sizeof v, '\0');
  std::memcpy(b.data() + at, &v, sizeof v);
}

std::string fixed(const std::string& s, std::size_t n) {
  std::string out = s.substr(0, n);
  out.resize(n, '\0');
  return out;
}

int header_size(int minor) { return minor >= 4 ? 375 : minor == 3 ? 235 : 227; }

std::string las_bytes(const TestLas& las) {
  const int hsize = header_size(las.minor);
  const int length = kMinLength[las.format] + las.extra_bytes;
  std::string vlr_bytes;
  for (const TestVlr& v : las.vlrs) {
    std::string h(54, '\0');
    h.replace(2, 16, fixed(v.user_id, 16));
    put<std::uint16_t>(h, 18, v.record_id);
    put<std::uint16_t>(h, 20, static_cast<std::uint16_t>(v.data.size()));
    h.replace(22, 32, fixed("test record", 32));
    vlr_bytes += h + v.data;
  }
  const std::uint32_t point_offset = static_cast<std::uint32_t>(hsize + vlr_bytes.size());
  std::string b(static_cast<std::size_t>(hsize), '\0');
  b.replace(0, 4, "LASF");
  put<std::uint16_t>(b, 6, las.global_encoding);
  b[24] = 1;
  b[25] = static_cast<char>(las.minor);
  b.replace(26, 32, fixed("tinopt test", 32));
  b.replace(58, 32, fixed("test_las_reader", 32));
  put<std::uint16_t>(b, 94, static_cast<std::uint16_t>(hsize));
  put<std::uint32_t>(b, 96, point_offset);
  put<std::uint32_t>(b, 100, static_cast<std::uint32_t>(las.vlrs.size()));
  b[104] = static_cast<char>(las.format | las.format_byte_bits);
  put<std::uint16_t>(b, 105, static_cast<std::uint16_t>(length));
  const auto n = static_cast<std::uint32_t>(las.points.size());
  std::uint32_t legacy = las.legacy_count_zero ? 0 : n;
  if (las.legacy_count_override >= 0) legacy = static_cast<std::uint32_t>(las.legacy_count_override);
  put<std::uint32_t>(b, 107, legacy);
  put<double>(b, 131, las.scale.x);
  put<double>(b, 139, las.scale.y);
  put<double>(b, 147, las.scale.z);
  put<double>(b, 155, las.offset.x);
  put<double>(b, 163, las.offset.y);
  put<double>(b, 171, las.offset.z);
  b += vlr_bytes;
  const bool extended = las.format >= 6;
  for (const TestPoint& p : las.points) {
    std::string r(static_cast<std::size_t>(length), '\xAB');  // junk in every field the reader must ignore
    put<std::int32_t>(r, 0, p.x);
    put<std::int32_t>(r, 4, p.y);
    put<std::int32_t>(r, 8, p.z);
    if (extended) {
      r[14] = static_cast<char>((p.ret & 15) | (p.of << 4));
      r[15] = static_cast<char>((p.withheld ? 4 : 0) | 1 | 8 | 0x30);  // synthetic + overlap + channel bits
      r[16] = static_cast<char>(p.cls);
    } else {
      r[14] = static_cast<char>((p.ret & 7) | ((p.of & 7) << 3) | 0x40);  // scan direction bit set
      r[15] = static_cast<char>((p.cls & 31) | 0x60 | (p.withheld ? 0x80 : 0));  // synthetic + key-point set
    }
    b += r;
  }
  if (las.minor >= 4) {
    put<std::uint64_t>(b, 235, las.evlrs.empty() ? 0 : b.size());
    put<std::uint32_t>(b, 243, static_cast<std::uint32_t>(las.evlrs.size()));
    put<std::uint64_t>(b, 247, las.points.size());
    for (const TestVlr& v : las.evlrs) {
      std::string h(60, '\0');
      h.replace(2, 16, fixed(v.user_id, 16));
      put<std::uint16_t>(h, 18, v.record_id);
      put<std::uint64_t>(h, 20, v.data.size());
      h.replace(28, 32, fixed("test evlr", 32));
      b += h + v.data;
    }
  }
  return b;
}

std::string write_las(const TempDir& tmp, const std::string& name, const TestLas& las) {
  const std::string path = tmp / name;
  tinopt::test::write_file(path, las_bytes(las));
  return path;
}

// Integer coordinates spread over the full int32 range, so that scale and offset matter in every digit.
std::vector<TestPoint> random_test_points(std::size_t n, std::uint64_t seed, int max_class) {
  tinopt::Rng rng(seed);
  std::vector<TestPoint> pts(n);
  for (TestPoint& p : pts) {
    p.x = static_cast<std::int32_t>(rng.next());
    p.y = static_cast<std::int32_t>(rng.next());
    p.z = static_cast<std::int32_t>(rng.next() >> 40);
    p.cls = static_cast<int>(rng.below(static_cast<std::uint32_t>(max_class + 1)));
    p.of = 1 + static_cast<int>(rng.below(5));
    p.ret = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(p.of)));
    p.withheld = rng.below(4) == 0;
  }
  return pts;
}

LasReadOptions keep_everything() {
  LasReadOptions o;
  o.keep_withheld = true;
  o.keep_noise = true;
  return o;
}

std::string error_of(const std::string& path, const LasReadOptions& options = {}) {
  try {
    tinopt::read_las_points(path, options);
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- Versions, formats, coordinates ----

TEST(LasReader, EveryVersionAndPointFormatReadsExactCoordinates) {
  TempDir tmp;
  for (int minor = 0; minor <= 4; ++minor) {
    for (int format = 0; format <= 10; ++format) {
      SCOPED_TRACE("LAS 1." + std::to_string(minor) + " format " + std::to_string(format));
      TestLas las;
      las.minor = minor;
      las.format = format;
      las.extra_bytes = (format % 3) * 5;  // 0, 5 or 10 extra bytes
      las.scale = {0.000123, 0.0037, 0.00091};
      las.offset = {512345.678, -4123456.25, 98.7};
      las.points = random_test_points(300, static_cast<std::uint64_t>(minor * 11 + format), format >= 6 ? 255 : 31);
      const std::string path = write_las(tmp, "v" + std::to_string(minor) + "f" + std::to_string(format) + ".las", las);

      LasReadStats stats;
      const PointCloud cloud = tinopt::read_las_points(path, keep_everything(), &stats);
      ASSERT_EQ(cloud.points.size(), las.points.size());
      for (std::size_t i = 0; i < las.points.size(); ++i) {
        const TestPoint& p = las.points[i];
        ASSERT_EQ(cloud.points[i].x, static_cast<double>(p.x) * las.scale.x + las.offset.x) << "point " << i;
        ASSERT_EQ(cloud.points[i].y, static_cast<double>(p.y) * las.scale.y + las.offset.y) << "point " << i;
        ASSERT_EQ(cloud.points[i].z, static_cast<double>(p.z) * las.scale.z + las.offset.z) << "point " << i;
      }
      EXPECT_EQ(stats.records, 300u);
      EXPECT_EQ(stats.points, 300u);
      EXPECT_EQ(stats.header.version_minor, minor);
      EXPECT_EQ(stats.header.point_format, format);
      EXPECT_EQ(stats.header.record_length, kMinLength[format] + las.extra_bytes);
      EXPECT_EQ(stats.header.header_size, header_size(minor));
      EXPECT_TRUE(cloud.crs.empty());
      EXPECT_TRUE(stats.warnings.empty());
    }
  }
}

TEST(LasReader, MinimumRecordLengths) {
  const int expected[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  for (int f = 0; f <= 10; ++f) EXPECT_EQ(tinopt::las_min_record_length(f), expected[f]);
  EXPECT_EQ(tinopt::las_min_record_length(11), 0);
}

TEST(LasReader, HeaderSummary) {
  TempDir tmp;
  TestLas las;
  las.minor = 3;
  las.vlrs = {{"someone", 7, "abc"}, {"LASF_Spec", 4, std::string(192, 'x')}};
  las.points = {{100, 200, 300}, {-50, 400, 10}};
  std::string bytes = las_bytes(las);
  put<double>(bytes, 179, 9.5);   // max x
  put<double>(bytes, 187, -0.5);  // min x
  const std::string path = tmp / "summary.las";
  tinopt::test::write_file(path, bytes);
  const tinopt::LasHeader h = tinopt::read_las_header(path);
  EXPECT_EQ(h.version_major, 1);
  EXPECT_EQ(h.version_minor, 3);
  EXPECT_EQ(h.point_count, 2u);
  EXPECT_EQ(h.header_size, 235);
  EXPECT_EQ(h.point_data_offset, 235u + 54 + 3 + 54 + 192);
  EXPECT_EQ(h.max.x, 9.5);
  EXPECT_EQ(h.min.x, -0.5);
  EXPECT_EQ(h.software, "test_las_reader");
  ASSERT_EQ(h.vlrs.size(), 2u);
  EXPECT_EQ(h.vlrs[0].user_id, "someone");
  EXPECT_EQ(h.vlrs[0].record_id, 7);
  EXPECT_EQ(h.vlrs[0].data_length, 3u);
  EXPECT_EQ(h.vlrs[0].data_offset, 235u + 54);
  EXPECT_EQ(h.vlrs[1].data_length, 192u);
  EXPECT_FALSE(h.vlrs[1].extended);
  EXPECT_FALSE(h.compressed);
  EXPECT_EQ(h.file_size, bytes.size());
}

TEST(LasReader, Las14UsesThe64BitCount) {
  TempDir tmp;
  TestLas las;
  las.minor = 4;
  las.format = 6;
  las.points = random_test_points(40, 5, 6);
  las.legacy_count_zero = true;
  LasReadStats stats;
  PointCloud cloud = tinopt::read_las_points(write_las(tmp, "zero.las", las), keep_everything(), &stats);
  EXPECT_EQ(cloud.points.size(), 40u);
  EXPECT_EQ(stats.header.legacy_point_count, 0u);
  EXPECT_EQ(stats.header.point_count, 40u);
  // A legacy count that disagrees with the 64-bit one is ignored too.
  las.legacy_count_zero = false;
  las.legacy_count_override = 7;
  cloud = tinopt::read_las_points(write_las(tmp, "differs.las", las), keep_everything(), &stats);
  EXPECT_EQ(cloud.points.size(), 40u);
  EXPECT_EQ(stats.header.legacy_point_count, 7u);
}

TEST(LasReader, ProgressEndsAtOne) {
  TempDir tmp;
  TestLas las;
  las.points = random_test_points(1000, 9, 6);
  std::vector<double> seen;
  tinopt::read_las_points(write_las(tmp, "p.las", las), keep_everything(), nullptr,
                          [&](double f) { seen.push_back(f); });
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 1.0);
}

// ---- Filters ----

// Ten points whose fate under each filter is worked out by hand; x is the point's index.
std::vector<TestPoint> filter_points() {
  return {
      {0, 0, 0, 2, 1, 1, false},  {1, 0, 0, 2, 1, 2, false},  {2, 0, 0, 2, 2, 2, false},
      {3, 0, 0, 1, 1, 1, false},  {4, 0, 0, 7, 1, 1, false},  {5, 0, 0, 18, 1, 1, false},
      {6, 0, 0, 2, 1, 1, true},   {7, 0, 0, 7, 1, 1, true},   {8, 0, 0, 9, 3, 3, false},
      {9, 0, 0, 2, 2, 3, false},
  };
}

std::vector<int> kept_indices(const PointCloud& cloud) {
  std::vector<int> ids;
  for (const Vec3& p : cloud.points) ids.push_back(static_cast<int>(p.x));
  return ids;
}

struct FilterCase {
  LasReadOptions options;
  std::vector<int> kept;
  std::uint64_t withheld, noise, cls, returns;
};

TEST(LasReader, FiltersAndTheirDropCounts) {
  TempDir tmp;
  std::vector<FilterCase> cases;
  cases.push_back({{}, {0, 1, 2, 3, 8, 9}, 2, 2, 0, 0});
  cases.push_back({keep_everything(), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 0, 0, 0, 0});
  LasReadOptions o;
  o.classes = {2, 9};
  cases.push_back({o, {0, 1, 2, 8, 9}, 2, 2, 1, 0});
  o.returns = LasReturns::Last;
  cases.push_back({o, {0, 2, 8}, 2, 2, 1, 2});
  o.classes = {2};
  o.returns = LasReturns::First;
  cases.push_back({o, {0, 1}, 2, 2, 2, 2});
  o = {};
  o.classes = {7};  // a noise class asked for by name is kept; the other noise class is still noise
  cases.push_back({o, {4}, 2, 1, 6, 0});
  o = {};
  o.keep_withheld = true;
  cases.push_back({o, {0, 1, 2, 3, 6, 8, 9}, 0, 3, 0, 0});
  for (int format : {1, 6}) {
    TestLas las;
    las.format = format;
    las.minor = format >= 6 ? 4 : 2;
    las.scale = {1, 1, 1};
    las.points = filter_points();
    const std::string path = write_las(tmp, "filters" + std::to_string(format) + ".las", las);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      SCOPED_TRACE("format " + std::to_string(format) + " case " + std::to_string(k));
      LasReadStats stats;
      const PointCloud cloud = tinopt::read_las_points(path, cases[k].options, &stats);
      EXPECT_EQ(kept_indices(cloud), cases[k].kept);
      EXPECT_EQ(stats.dropped_withheld, cases[k].withheld);
      EXPECT_EQ(stats.dropped_noise, cases[k].noise);
      EXPECT_EQ(stats.dropped_class, cases[k].cls);
      EXPECT_EQ(stats.dropped_returns, cases[k].returns);
      EXPECT_EQ(stats.records, 10u);
      EXPECT_EQ(stats.points, cases[k].kept.size());
    }
  }
}

TEST(LasReader, ClassIsFiveBitsInLegacyFormatsAndAByteInNewOnes) {
  TempDir tmp;
  LasReadOptions o;
  o.classes = {40};
  TestLas las;
  las.scale = {1, 1, 1};
  las.points = {{0, 0, 0, 40}, {1, 0, 0, 8}};  // 40 & 31 == 8 in formats 0–5
  las.format = 6;
  las.minor = 4;
  EXPECT_EQ(kept_indices(tinopt::read_las_points(write_las(tmp, "f6.las", las), o)), std::vector<int>{0});
  las.format = 3;
  las.minor = 2;
  o.classes = {8};
  EXPECT_EQ(kept_indices(tinopt::read_las_points(write_las(tmp, "f3.las", las), o)), (std::vector<int>{0, 1}));
}

TEST(LasReader, ParseClassList) {
  EXPECT_EQ(tinopt::parse_class_list("2,9"), (std::vector<int>{2, 9}));
  EXPECT_EQ(tinopt::parse_class_list(" 2 , 18"), (std::vector<int>{2, 18}));
  EXPECT_THROW(tinopt::parse_class_list("2,x"), tinopt::Error);
  EXPECT_THROW(tinopt::parse_class_list("256"), tinopt::Error);
  EXPECT_THROW(tinopt::parse_class_list("2,,3"), tinopt::Error);
  EXPECT_THROW(tinopt::parse_class_list(""), tinopt::Error);
}

TEST(LasReader, ReadPointsReportsLasCounts) {
  TempDir tmp;
  TestLas las;
  las.scale = {1, 1, 1};
  las.points = filter_points();
  tinopt::PointReadOptions options;
  options.las.classes = {2, 9};
  tinopt::PointReadReport report;
  const PointCloud cloud = tinopt::read_points({write_las(tmp, "r.las", las)}, options, &report);
  ASSERT_EQ(report.files.size(), 1u);
  const tinopt::InputFileReport& f = report.files[0];
  EXPECT_EQ(f.format, "las");
  EXPECT_EQ(f.records, 10u);
  EXPECT_EQ(f.points, 5u);
  EXPECT_EQ(cloud.points.size(), 5u);
  EXPECT_EQ(f.dropped.at("withheld"), 2u);
  EXPECT_EQ(f.dropped.at("noise"), 2u);
  EXPECT_EQ(f.dropped.at("class"), 1u);
  EXPECT_EQ(f.dropped.at("returns"), 0u);
}

// ---- CRS ----

const char* kUtm33Wkt =
    "PROJCS[\"WGS 84 / UTM zone 33N\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
    "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],PROJECTION[\"Transverse_Mercator\"],"
    "PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_meridian\",15],PARAMETER[\"scale_factor\",0.9996],"
    "PARAMETER[\"false_easting\",500000],PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]";

std::string wkt_payload(const std::string& wkt) { return wkt + std::string(1, '\0'); }

std::string u16_payload(const std::vector<std::uint16_t>& v) {
  std::string s(v.size() * 2, '\0');
  std::memcpy(s.data(), v.data(), s.size());
  return s;
}

// GTModelType = projected, GTRasterType = area, ProjectedCSType = `epsg`.
std::vector<std::uint16_t> projected_keys(std::uint16_t epsg) {
  return {1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, epsg};
}

TEST(LasCrs, WktFromAnEvlr) {
  TempDir tmp;
  TestLas las;
  las.minor = 4;
  las.format = 6;
  las.global_encoding = 16;
  las.points = random_test_points(5, 1, 6);
  las.evlrs = {{"other", 1, "zzz"}, {"LASF_Projection", 2112, wkt_payload(kUtm33Wkt)}};
  LasReadStats stats;
  const PointCloud cloud = tinopt::read_las_points(write_las(tmp, "evlr.las", las), keep_everything(), &stats);
  EXPECT_THAT(cloud.crs, HasSubstr("UTM zone 33N"));
  EXPECT_EQ(stats.crs, cloud.crs);
  EXPECT_EQ(tinopt::crs_normalize(cloud.crs), cloud.crs);  // already in tinopt's WKT form
  EXPECT_EQ(cloud.points.size(), 5u);
  ASSERT_EQ(stats.header.vlrs.size(), 2u);
  EXPECT_TRUE(stats.header.vlrs[1].extended);
  EXPECT_EQ(stats.header.vlrs[1].record_id, 2112);
  EXPECT_TRUE(stats.warnings.empty());
}

TEST(LasCrs, GeoKeysProjectedCsType) {
  TempDir tmp;
  TestLas las;
  las.points = random_test_points(5, 2, 6);
  las.vlrs = {{"LASF_Projection", 34735, u16_payload(projected_keys(32632))}};
  LasReadStats stats;
  const PointCloud cloud = tinopt::read_las_points(write_las(tmp, "keys.las", las), {}, &stats);
  EXPECT_THAT(cloud.crs, HasSubstr("UTM zone 32N"));
  EXPECT_TRUE(stats.warnings.empty());
}

TEST(LasCrs, WktPreferredOverGeoKeys) {
  TempDir tmp;
  TestLas las;
  las.minor = 4;
  las.format = 6;
  las.global_encoding = 16;
  las.points = random_test_points(5, 3, 6);
  las.vlrs = {{"LASF_Projection", 34735, u16_payload(projected_keys(32632))},
              {"LASF_Projection", 2112, wkt_payload(kUtm33Wkt)}};
  const PointCloud cloud = tinopt::read_las_points(write_las(tmp, "both.las", las));
  EXPECT_THAT(cloud.crs, HasSubstr("UTM zone 33N"));
  EXPECT_THAT(cloud.crs, Not(HasSubstr("32N")));
}

// In runs (tiles plan): the runs carry the file's CRS from the first on, and with the rest they are the points
// and counts of one read.
TEST(LasReader, InRunsTheRunsAndTheRestAreTheWholeRead) {
  TempDir tmp;
  TestLas las;
  las.points = random_test_points(1600000, 9, 6);  // a quarter withheld, some noise
  las.vlrs = {{"LASF_Projection", 34735, u16_payload(projected_keys(32632))}};
  const std::string path = write_las(tmp, "big.las", las);
  LasReadStats whole_stats, run_stats;
  const PointCloud whole = tinopt::read_las_points(path, {}, &whole_stats);
  ASSERT_GT(whole.points.size(), tinopt::kPointRun);
  std::vector<Vec3> got;
  std::size_t runs = 0;
  const PointCloud rest = tinopt::read_las_points(path, {}, &run_stats, {}, [&](PointCloud& run) {
    ++runs;
    EXPECT_GE(run.points.size(), tinopt::kPointRun);
    EXPECT_THAT(run.crs, HasSubstr("UTM zone 32N"));
    got.insert(got.end(), run.points.begin(), run.points.end());
  });
  EXPECT_EQ(runs, 1u);
  got.insert(got.end(), rest.points.begin(), rest.points.end());
  EXPECT_TRUE(got == whole.points);
  EXPECT_EQ(rest.crs, whole.crs);
  EXPECT_EQ(run_stats.points, whole_stats.points);
  EXPECT_EQ(run_stats.dropped_withheld, whole_stats.dropped_withheld);
  EXPECT_GT(run_stats.dropped_withheld, 0u);

  // Through for_each_point_file: a file's runs, then its last points with the report complete. A second file
  // in another CRS is refused before any of its points is handed on.
  TestLas small;
  small.points = random_test_points(1000, 10, 6);
  small.vlrs = {{"LASF_Projection", 34735, u16_payload(projected_keys(32633))}};
  const std::string other = write_las(tmp, "small.las", small);
  struct Call {
    std::size_t file, points;
    bool last;
    std::size_t reported;
  };
  std::vector<Call> calls;
  std::vector<Vec3> handed;
  tinopt::PointReadReport report;
  const tinopt::PointFileSink sink = [&](std::size_t k, PointCloud&& c, const tinopt::InputFileReport& f, bool last) {
    calls.push_back({k, c.points.size(), last, f.points});
    EXPECT_EQ(f.format, "las");
    EXPECT_THAT(c.crs, HasSubstr("UTM zone 32N"));
    handed.insert(handed.end(), c.points.begin(), c.points.end());
  };
  tinopt::for_each_point_file({path, path}, {}, sink, &report, {}, true);
  ASSERT_EQ(calls.size(), 4u);
  for (const std::size_t k : {std::size_t{0}, std::size_t{2}}) {
    EXPECT_EQ(calls[k].file, k / 2);
    EXPECT_FALSE(calls[k].last);
    EXPECT_TRUE(calls[k + 1].last);
    EXPECT_EQ(calls[k + 1].reported, whole.points.size());
    EXPECT_EQ(calls[k].points + calls[k + 1].points, whole.points.size());
  }
  EXPECT_EQ(report.points, 2 * whole.points.size());
  EXPECT_EQ(report.files[1].dropped.at("withheld"), whole_stats.dropped_withheld);
  EXPECT_TRUE(std::equal(whole.points.begin(), whole.points.end(), handed.begin()));
  calls.clear();
  const std::string e = [&] {
    try {
      tinopt::for_each_point_file({other, path}, {}, [&](std::size_t k, PointCloud&&, const tinopt::InputFileReport&,
                                                          bool last) { calls.push_back({k, 0, last, 0}); },
                                  nullptr, {}, true);
    } catch (const tinopt::Error& err) {
      return std::string(err.what());
    }
    return std::string("(no error)");
  }();
  EXPECT_THAT(e, HasSubstr("big.las: its CRS differs from that of"));
  ASSERT_EQ(calls.size(), 1u);  // the small file alone
  EXPECT_EQ(calls[0].file, 0u);
}

TEST(LasCrs, GeoKeyInterpretations) {
  EXPECT_THAT(tinopt::crs_from_geotiff_keys(projected_keys(32632), {}, ""), HasSubstr("UTM zone 32N"));
  EXPECT_THAT(tinopt::crs_from_epsg_geokeys(projected_keys(32632)), HasSubstr("UTM zone 32N"));
  // GeographicType 4326 + VerticalCSType 5703 (NAVD88 height) -> a compound CRS.
  const std::vector<std::uint16_t> keys = {1, 1, 0, 2, 2048, 0, 1, 4326, 4096, 0, 1, 5703};
  const std::string compound = tinopt::crs_from_epsg_geokeys(keys);
  EXPECT_THAT(compound, HasSubstr("COMPOUNDCRS"));
  EXPECT_THAT(compound, HasSubstr("NAVD88"));
  // Through GDAL's GeoTIFF driver: UTM 32N + NAVD88 height.
  const std::vector<std::uint16_t> utm_navd = {1, 1, 0, 3, 1024, 0, 1, 1, 3072, 0, 1, 32632, 4096, 0, 1, 5703};
  const std::string gdal_compound = tinopt::crs_from_geotiff_keys(utm_navd, {}, "");
  EXPECT_THAT(gdal_compound, HasSubstr("COMPOUNDCRS"));
  EXPECT_THAT(gdal_compound, HasSubstr("UTM zone 32N"));
  EXPECT_THAT(gdal_compound, HasSubstr("NAVD88"));
  EXPECT_EQ(tinopt::crs_from_geotiff_keys({1, 1, 0, 1, 3072, 0, 1, 32767}, {}, ""), "");  // nothing usable
  EXPECT_EQ(tinopt::crs_from_epsg_geokeys({1, 1, 0, 1, 3072, 0, 1, 32767}), "");  // user-defined: no EPSG code
  EXPECT_EQ(tinopt::crs_from_epsg_geokeys({1, 1}), "");
}

TEST(LasCrs, UnreadableCrsIsAWarningNotAnError) {
  TempDir tmp;
  TestLas las;
  las.points = random_test_points(5, 4, 6);
  las.vlrs = {{"LASF_Projection", 2112, wkt_payload("this is not WKT")}};
  LasReadStats stats;
  PointCloud cloud = tinopt::read_las_points(write_las(tmp, "badwkt.las", las), {}, &stats);
  EXPECT_TRUE(cloud.crs.empty());
  ASSERT_FALSE(stats.warnings.empty());
  EXPECT_THAT(stats.warnings[0], HasSubstr("WKT"));

  las.vlrs = {{"LASF_Projection", 34735, u16_payload({1, 1, 0, 1, 3072, 0, 1, 32767})}};
  cloud = tinopt::read_las_points(write_las(tmp, "badkeys.las", las), {}, &stats);
  EXPECT_TRUE(cloud.crs.empty());
  ASSERT_FALSE(stats.warnings.empty());
  EXPECT_THAT(stats.warnings.back(), HasSubstr("GeoTIFF keys"));
  EXPECT_EQ(cloud.points.size(), 5u);
}

// ---- Corrupt files: each its own message naming the file and the field or byte offset ----

TestLas valid_las() {
  TestLas las;
  las.points = random_test_points(10, 6, 6);
  return las;
}

struct Corruption {
  const char* name;
  std::string bytes;
  const char* message;
};

TEST(LasReader, EveryCorruptionHasItsOwnError) {
  TempDir tmp;
  const std::string good = las_bytes(valid_las());
  std::vector<Corruption> cases;
  auto patched = [&](auto edit) {
    std::string b = good;
    edit(b);
    return b;
  };
  cases.push_back({"signature", patched([](std::string& b) { b[3] = 'G'; }), "bad signature at byte 0 ('LASG'"});
  cases.push_back({"header small", patched([](std::string& b) { put<std::uint16_t>(b, 94, 200); }),
                   "header size 200 (field at byte 94) is too small for LAS 1.2"});
  cases.push_back({"header large", patched([](std::string& b) { put<std::uint16_t>(b, 94, 60000); }),
                   "header size 60000 (field at byte 94) is larger than the file"});
  cases.push_back({"offset before header", patched([](std::string& b) { put<std::uint32_t>(b, 96, 200); }),
                   "offset to point data 200 (field at byte 96) is before the end of the 227-byte header"});
  cases.push_back({"offset beyond file", patched([](std::string& b) { put<std::uint32_t>(b, 96, 1000000); }),
                   "offset to point data 1000000 (field at byte 96) is beyond the end of the file"});
  cases.push_back({"record short", patched([](std::string& b) { put<std::uint16_t>(b, 105, 27); }),
                   "point record length 27 (field at byte 105) is too short for point format 1"});
  cases.push_back({"format", patched([](std::string& b) { b[104] = 11; }), "unknown point data format 11 (field at byte 104)"});
  cases.push_back({"count", patched([](std::string& b) { put<std::uint32_t>(b, 107, 1000); }),
                   "header says 1000 point records (field at byte 107), but the 280 bytes from the point data at "
                   "byte 227 to the end of the file hold only 10 records of 28 bytes"});
  cases.push_back({"version", patched([](std::string& b) { b[25] = 5; }), "unsupported LAS version 1.5 (bytes 24-25)"});
  cases.push_back({"major version", patched([](std::string& b) { b[24] = 2; }), "unsupported LAS version 2.2"});
  cases.push_back({"truncated header", good.substr(0, 100), "truncated file: it has 100 bytes"});
  {
    TestLas las = valid_las();
    las.vlrs = {{"someone", 1, "0123456789"}};
    std::string b = las_bytes(las);
    put<std::uint16_t>(b, 227 + 20, 40);  // the VLR now claims 40 bytes, 30 more than there are before the points
    cases.push_back({"vlr", b, "VLR 1 of 1 ('someone'/1) at byte 227 runs past the start of the point data at byte 291"});
    b = las_bytes(las);
    put<std::uint32_t>(b, 100, 2);  // a second VLR that is not there
    cases.push_back({"vlr count", b, "VLR 2 of 2 at byte 291 runs past the start of the point data at byte 291"});
  }
  {
    TestLas las = valid_las();
    las.minor = 4;
    las.evlrs = {{"someone", 1, std::string(100, 'e')}};
    const std::string b = las_bytes(las);
    cases.push_back({"evlr truncated", b.substr(0, b.size() - 50), "truncated file: EVLR 1 of 1 ('someone'/1) at byte 655"});
    std::string c = b;
    put<std::uint64_t>(c, 235, 100);
    cases.push_back({"evlr start", c, "start of first EVLR 100 (field at byte 235) is before the point data"});
  }
  std::vector<std::string> seen;
  for (const Corruption& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = tmp / (std::string("bad_") + std::to_string(seen.size()) + ".las");
    tinopt::test::write_file(path, c.bytes);
    const std::string message = error_of(path);
    EXPECT_THAT(message, HasSubstr(path + ": "));
    EXPECT_THAT(message, HasSubstr(c.message));
    EXPECT_EQ(message.find('\n'), std::string::npos);
    EXPECT_THROW(tinopt::read_las_header(path), tinopt::Error);
    seen.push_back(message.substr(path.size()));
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "two corruptions gave the same message";
}

// ---- Lying headers: ceilings checked against the file size before anything is allocated or read ----

// A few hundred bytes claiming 4 billion points (legacy count) or 2^40 (LAS 1.4): refused from the header,
// before the reader reserves room for the points (4 G × 24 bytes).
TEST(LasLimits, BillionsOfPointsInAFewHundredBytesFailFromTheHeader) {
  TempDir tmp;
  TestLas las = valid_las();
  std::string b = las_bytes(las);
  put<std::uint32_t>(b, 107, 0xFFFFFFFFu);
  const std::string legacy = tmp / "legacy.las";
  tinopt::test::write_file(legacy, b);
  EXPECT_EQ(error_of(legacy), legacy + ": header says 4294967295 point records (field at byte 107), but the 280 bytes "
                              "from the point data at byte 227 to the end of the file hold only 10 records of 28 bytes");
  las.minor = 4;
  b = las_bytes(las);
  put<std::uint64_t>(b, 247, std::uint64_t{1} << 40);
  const std::string wide = tmp / "wide.las";
  tinopt::test::write_file(wide, b);
  EXPECT_THAT(error_of(wide), HasSubstr(": header says 1099511627776 point records (field at byte 247)"));
  EXPECT_THROW(tinopt::read_las_header(wide), tinopt::Error);
}

// LAZ: the count cannot be checked against compressed records, so 4 billion claimed points must not be
// reserved up front (96 GB: std::bad_alloc) before the decoder finds the data missing.
TEST(LasLimits, LazClaimingBillionsOfPointsFailsWithoutAllocatingThem) {
  TempDir tmp;
  TestLas las = valid_las();
  las.format_byte_bits = 0x80;
  std::string b = las_bytes(las);
  put<std::uint32_t>(b, 107, 0xFFFFFFFFu);
  const std::string path = tmp / "lying.laz";
  tinopt::test::write_file(path, b);
  EXPECT_THROW(tinopt::read_las_points(path), tinopt::Error);
}

// A scale of zero or NaN, an infinite offset, or a scale so large that X * scale overflows: no finite points.
TEST(LasLimits, ScaleAndOffsetMustGiveFiniteCoordinates) {
  TempDir tmp;
  const std::string good = las_bytes(valid_las());
  const std::pair<std::size_t, double> cases[] = {{131, 0.0}, {139, std::nan("")}, {147, 1e300}, {171, INFINITY}};
  for (const auto& [at, value] : cases) {
    std::string b = good;
    put<double>(b, at, value);
    const std::string path = tmp / ("scale" + std::to_string(at) + ".las");
    tinopt::test::write_file(path, b);
    EXPECT_THAT(error_of(path), HasSubstr(path + ": scale factor of zero, or scale and offset not finite")) << at;
  }
}

// The valid file as LAS 1.4 with one WKT EVLR at its end.
std::string las14_with_wkt_evlr(const std::string& wkt) {
  TestLas las = valid_las();
  las.minor = 4;
  las.evlrs = {{"LASF_Projection", 2112, wkt}};
  return las_bytes(las);
}

// A 2 GiB EVLR in a file of 700 bytes is refused from its 60-byte header, before its payload is read.
TEST(LasLimits, TwoGigabyteEvlrFailsFromItsHeader) {
  TempDir tmp;
  std::string b = las14_with_wkt_evlr("GEOGCS[]");
  const std::size_t evlr = b.size() - 60 - 8;
  put<std::uint64_t>(b, evlr + 20, std::uint64_t{2} << 30);
  const std::string path = tmp / "evlr.las";
  tinopt::test::write_file(path, b);
  EXPECT_EQ(error_of(path), path + ": truncated file: EVLR 1 of 1 ('LASF_Projection'/2112) at byte " + std::to_string(evlr) +
                                " claims 2147483648 bytes, past the end of the file (" + std::to_string(b.size()) + " bytes)");
}

// Ceiling (las_reader.cpp kMaxCrsRecord): a CRS record over 16 MiB is not read; the points still are.
// The file is sparse, so the 17 MiB record costs no disk.
TEST(LasLimits, CrsRecordOver16MiBIsIgnoredWithAWarning) {
  TempDir tmp;
  std::string b = las14_with_wkt_evlr("");
  const std::uint64_t length = (std::uint64_t{16} << 20) + 1;
  put<std::uint64_t>(b, b.size() - 60 + 20, length);
  const std::string path = tmp / "big_crs.las";
  tinopt::test::write_file(path, b);
  std::filesystem::resize_file(path, b.size() + length);
  LasReadStats stats;
  EXPECT_EQ(tinopt::read_las_points(path, keep_everything(), &stats).points.size(), 10u);
  EXPECT_THAT(stats.warnings, ::testing::Contains("LASF_Projection/2112 record of 16777217 bytes ignored"));
  EXPECT_EQ(stats.crs, "");
}

TEST(LasReader, MissingFile) {
  TempDir tmp;
  EXPECT_THAT(error_of(tmp / "missing.las"), HasSubstr("cannot open"));
}

// ---- LAZ ----

TEST(LasReader, LazWithoutAUsableVlrIsAnError) {
  TempDir tmp;
  TestLas las = valid_las();
  las.format_byte_bits = 0x80;
  const std::string bit7 = write_las(tmp, "bit7.las", las);
  las.format_byte_bits = 0x40;
  const std::string bit6 = write_las(tmp, "bit6.las", las);
  las.format_byte_bits = 0;
  las.vlrs = {{"laszip encoded", 22204, std::string(34, '\0')}};
  const std::string vlr = write_las(tmp, "vlr.las", las);
  las.vlrs.clear();
  const std::string ext = write_las(tmp, "plain.laz", las);
  const std::string plain = write_las(tmp, "plain.las", las);
  for (const std::string& path : {bit7, bit6}) {
    SCOPED_TRACE(path);
    EXPECT_EQ(error_of(path), path + ": the point format byte (byte 104) says LAZ (compressed) but there is no "
                                     "'laszip encoded'/22204 VLR describing the compression");
  }
  EXPECT_THAT(error_of(vlr), HasSubstr(vlr + ": LAZ compressor 0 (none) in the laszip VLR at byte "));
  // An uncompressed file named .laz is read as the LAS it is: the extension alone decides nothing.
  EXPECT_EQ(tinopt::read_las_points(ext).points.size(), tinopt::read_las_points(plain).points.size());
  EXPECT_GT(tinopt::read_las_points(ext).points.size(), 0u);
  EXPECT_TRUE(tinopt::read_las_header(bit7).compressed);
  EXPECT_TRUE(tinopt::read_las_header(vlr).compressed);
  EXPECT_EQ(tinopt::read_las_header(bit7).point_format, 1);
}

// ---- The shared sample files ----

std::string sample(const std::string& name) {
  return std::string(TINOPT_SHARED_DATA_DIR) + "/las/" + name;
}

#define REQUIRE_SAMPLE(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present"

void expect_bounds(const PointCloud& c, Vec3 lo, Vec3 hi, double tol) {
  Vec3 mn = c.points.front(), mx = c.points.front();
  for (const Vec3& p : c.points) {
    mn = {std::min(mn.x, p.x), std::min(mn.y, p.y), std::min(mn.z, p.z)};
    mx = {std::max(mx.x, p.x), std::max(mx.y, p.y), std::max(mx.z, p.z)};
  }
  EXPECT_NEAR(mn.x, lo.x, tol);
  EXPECT_NEAR(mn.y, lo.y, tol);
  EXPECT_NEAR(mn.z, lo.z, tol);
  EXPECT_NEAR(mx.x, hi.x, tol);
  EXPECT_NEAR(mx.y, hi.y, tol);
  EXPECT_NEAR(mx.z, hi.z, tol);
}

TEST(LasSamples, Simple) {
  const std::string path = sample("simple.las");
  REQUIRE_SAMPLE(path);
  LasReadStats stats;
  PointCloud c = tinopt::read_las_points(path, {}, &stats);
  EXPECT_EQ(c.points.size(), 1065u);
  EXPECT_EQ(stats.header.version_minor, 2);
  EXPECT_EQ(stats.header.point_format, 3);
  EXPECT_EQ(stats.header.record_length, 34);
  EXPECT_TRUE(c.crs.empty());
  expect_bounds(c, {635619.85, 848899.70, 406.59}, {638982.55, 853535.43, 586.38}, 0.0051);
  LasReadOptions ground;
  ground.classes = {2};
  c = tinopt::read_las_points(path, ground, &stats);
  EXPECT_EQ(c.points.size(), 276u);
  EXPECT_EQ(stats.dropped_class, 789u);
}

TEST(LasSamples, SimpleLazIsRead) {
  const std::string path = sample("simple.laz");
  REQUIRE_SAMPLE(path);
  EXPECT_TRUE(tinopt::read_las_header(path).compressed);
  const PointCloud c = tinopt::read_las_points(path);
  EXPECT_EQ(c.points.size(), 1065u);
  expect_bounds(c, {635619.85, 848899.70, 406.59}, {638982.55, 853535.43, 586.38}, 0.0051);
}

TEST(LasSamples, Simple14) {
  const std::string path = sample("simple1_4.las");
  REQUIRE_SAMPLE(path);
  LasReadStats stats;
  const PointCloud c = tinopt::read_las_points(path, {}, &stats);
  EXPECT_EQ(c.points.size(), 22600u);
  EXPECT_EQ(stats.header.point_format, 7);
  EXPECT_EQ(stats.header.header_size, 375);
  EXPECT_EQ(stats.header.evlr_count, 1u);
  EXPECT_FALSE(c.crs.empty());
  expect_bounds(c, {1, 1, 44}, {226, 100, 254}, 1e-6);
}

TEST(LasSamples, Las14WithEvlr) {
  const std::string path = sample("1_4_w_evlr.las");
  REQUIRE_SAMPLE(path);
  LasReadStats stats;
  const PointCloud c = tinopt::read_las_points(path, {}, &stats);
  EXPECT_EQ(c.points.size(), 1000u);
  EXPECT_EQ(stats.header.point_format, 6);
  EXPECT_THAT(c.crs, HasSubstr("New Mexico"));
  expect_bounds(c, {1694038.45, 1816492.71, 5592.75}, {1694539.68, 1816497.98, 5599.07}, 0.0051);
}

TEST(LasSamples, BothWktAndGeoTiff) {
  const std::string path = sample("file_with_both_wkt_and_geotiff_vlrs.las");
  REQUIRE_SAMPLE(path);
  LasReadStats stats;
  PointCloud c = tinopt::read_las_points(path, {}, &stats);
  EXPECT_EQ(stats.records, 25408u);
  EXPECT_EQ(stats.dropped_noise, 25u);
  EXPECT_EQ(c.points.size(), 25408u - 25u);
  EXPECT_THAT(c.crs, HasSubstr("Nebraska"));
  EXPECT_TRUE(stats.warnings.empty());
  LasReadOptions ground;
  ground.classes = {2};
  c = tinopt::read_las_points(path, ground, &stats);
  EXPECT_EQ(c.points.size(), 9808u);

  // Its GeoTIFF keys alone: EPSG:32104 with the linear unit overridden to US survey feet, which only the
  // full GeoTIFF interpretation honours (the EPSG code alone would say metres).
  std::vector<std::uint16_t> keys;
  std::vector<double> doubles;
  std::string ascii;
  const std::string bytes = tinopt::test::read_file(path);
  for (const tinopt::LasVlrInfo& v : stats.header.vlrs) {
    const std::string data = bytes.substr(v.data_offset, v.data_length);
    if (v.record_id == 34735) keys.resize(data.size() / 2), std::memcpy(keys.data(), data.data(), keys.size() * 2);
    if (v.record_id == 34736) doubles.resize(data.size() / 8), std::memcpy(doubles.data(), data.data(), doubles.size() * 8);
    if (v.record_id == 34737) ascii = data;
  }
  const std::string from_keys = tinopt::crs_from_geotiff_keys(keys, doubles, ascii);
  EXPECT_THAT(from_keys, HasSubstr("Nebraska"));
  EXPECT_THAT(from_keys, HasSubstr("US survey foot"));
  EXPECT_THAT(from_keys, Not(HasSubstr("VERTCRS")));  // a vertical units key alone is not a vertical CRS
  EXPECT_THAT(tinopt::crs_from_epsg_geokeys(keys), HasSubstr("metre"));
  EXPECT_EQ(stats.dropped_class + stats.dropped_noise, 25408u - 9808u);
}

// ---- CLI ----

TEST(LasCli, TriangulateWithClassFilterReportsDrops) {
  TempDir tmp;
  TestLas las;
  las.scale = {0.5, 0.5, 0.1};
  las.offset = {1000, 2000, 0};
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      las.points.push_back({i * 7 + (j % 3), j * 5 + (i % 2), i * j, (i + j) % 3 == 0 ? 1 : 2, 1, 1, false});
  const std::string in = write_las(tmp, "grid.las", las);  // 34 of the 100 points are class 1
  const std::string out = tmp / "out.ply";
  const auto r = tinopt::test::run_tinopt("triangulate '" + in + "' --classes 2 -o '" + out + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("66 of 100 records kept; dropped: 34 class"));
  EXPECT_TRUE(std::filesystem::exists(out));
  const tinopt::LasHeader h = tinopt::read_las_header(in);
  EXPECT_EQ(h.point_count, 100u);
}

TEST(LasCli, CorruptFileFailsCleanly) {
  TempDir tmp;
  std::string bytes = las_bytes(valid_las());
  put<std::uint32_t>(bytes, 107, 99);
  const std::string in = tmp / "corrupt.las";
  tinopt::test::write_file(in, bytes);
  const std::string out = tmp / "out.ply";
  const auto r = tinopt::test::run_tinopt("triangulate '" + in + "' -o '" + out + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("tinopt: error: " + in + ": header says 99 point records"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
