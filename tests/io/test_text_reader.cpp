// Tests of the XYZ / CSV / PTS text reader: formats, headers, columns, precision, errors and streaming.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/error.h"
#include "io/text_reader.h"

namespace tinopt {
// Lets gtest print points readably when a comparison fails.
void PrintTo(const Vec3& v, std::ostream* os) { *os << "(" << v.x << ", " << v.y << ", " << v.z << ")"; }
}  // namespace tinopt

namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using tinopt::parse_text_points;
using tinopt::PointCloud;
using tinopt::read_text_points;
using tinopt::TextReadOptions;
using tinopt::TextReadStats;
using tinopt::Vec3;
using Points = std::vector<Vec3>;

PointCloud parse(std::string_view text, const TextReadOptions& options = {}, TextReadStats* stats = nullptr) {
  return parse_text_points(text, "pts.xyz", options, stats);
}

TextReadOptions columns(int x, int y, int z) {
  TextReadOptions options;
  options.columns = {x, y, z};
  return options;
}

// The message of the Error that parsing throws, or "(no error)".
std::string error_of(std::string_view text, const TextReadOptions& options = {}) {
  try {
    parse(text, options);
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string read_error_of(const std::string& path) {
  try {
    read_text_points(path, {});
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string column_list_error_of(const std::string& spec) {
  try {
    tinopt::parse_column_list(spec);
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A file in the test temp dir, unique per process and test, removed afterwards.
class TempFile {
 public:
  explicit TempFile(std::string_view contents) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = ::testing::TempDir() + "tinopt_" + info->name() + "_" + std::to_string(::getpid()) + ".xyz";
    std::ofstream out(path_, std::ios::binary);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    EXPECT_TRUE(out.good()) << "cannot write " << path_;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string shortest(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  EXPECT_EQ(ec, std::errc());
  return std::string(buf, end);
}

// Many lines of varied length and form (comments, blanks, CRLF, extra columns) so block boundaries fall anywhere.
std::string varied_text(int lines) {
  std::string text = "Easting Northing Height Intensity\n";
  std::uint64_t state = 12345;
  for (int i = 0; i < lines; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double x = 500000.0 + static_cast<double>(state >> 40) / 1024.0;
    const double y = 5400000.0 + static_cast<double>((state >> 20) & 0xfffff) / 7.0;
    const double z = static_cast<double>(state & 0xffff) / 100.0 - 50.0;
    if (i % 997 == 0) text += "# block comment\n";
    if (i % 1009 == 0) text += "\n";
    text += shortest(x) + (i % 3 ? " " : "\t ") + shortest(y) + "  " + shortest(z);
    if (i % 5 == 0) (text += ' ') += std::to_string(i);
    if (i % 7 == 0) text += " # note";
    text += i % 11 == 0 ? "\r\n" : "\n";
  }
  return text;
}

// ---------------------------------------------------------------- separators

TEST(TextReaderSeparators, Space) {
  EXPECT_EQ(parse("1 2 3\n4 5 6\n").points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderSeparators, Tab) {
  EXPECT_EQ(parse("1\t2\t3\n4.5\t5.5\t6.5\n").points, (Points{{1, 2, 3}, {4.5, 5.5, 6.5}}));
}

TEST(TextReaderSeparators, RunsOfSpacesAndTabsCountOnce) {
  EXPECT_EQ(parse("   1    2 \t\t 3   \n\t4\t \t5 6\t\n").points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderSeparators, Comma) {
  EXPECT_EQ(parse("1,2,3\n-4.25,5e2,6\n").points, (Points{{1, 2, 3}, {-4.25, 500, 6}}));
}

TEST(TextReaderSeparators, CommaWithBlanksAroundFields) {
  EXPECT_EQ(parse("1, 2 ,\t3\n").points, (Points{{1, 2, 3}}));
}

TEST(TextReaderSeparators, Semicolon) {
  EXPECT_EQ(parse("1;2;3\n4 ; 5 ; 6\n").points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderSeparators, SemicolonWinsOverDecimalComma) {
  EXPECT_EQ(error_of("x;y;z\n1,5;2,5;3,5\n"), "pts.xyz:2: field 1 '1,5' is not a number");
}

TEST(TextReaderSeparators, LeadingPlusSign) {
  EXPECT_EQ(parse("+1 -2 +3e2\n").points, (Points{{1, -2, 300}}));
}

// ---------------------------------------------------------------- header

TEST(TextReaderHeader, XYZ) {
  TextReadStats stats;
  const PointCloud cloud = parse("x y z\n1 2 3\n", {}, &stats);
  EXPECT_EQ(cloud.points, (Points{{1, 2, 3}}));
  EXPECT_TRUE(stats.header);
  EXPECT_EQ(stats.columns, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(stats.skipped_lines, 1u);
  EXPECT_FALSE(cloud.lonlat_named);
}

TEST(TextReaderHeader, NamesChooseColumnsInAnyOrder) {
  TextReadStats stats;
  EXPECT_EQ(parse("Z,X,Y\n3,1,2\n", {}, &stats).points, (Points{{1, 2, 3}}));
  EXPECT_EQ(stats.columns, (std::array<int, 3>{2, 3, 1}));
}

TEST(TextReaderHeader, EastingNorthingElevationSemicolon) {
  TextReadStats stats;
  const PointCloud cloud = parse("Easting;Northing;Elevation\n512345.5;5412345.25;100.125\n", {}, &stats);
  EXPECT_EQ(cloud.points, (Points{{512345.5, 5412345.25, 100.125}}));
  EXPECT_TRUE(stats.header);
  EXPECT_FALSE(cloud.lonlat_named);
}

TEST(TextReaderHeader, QuotedLonLatAlt) {
  const PointCloud cloud = parse("\"lon\",\"lat\",\"alt\"\n7.5,47.25,500\n");
  EXPECT_EQ(cloud.points, (Points{{7.5, 47.25, 500}}));
  EXPECT_TRUE(cloud.lonlat_named);
}

TEST(TextReaderHeader, ENH) {
  const PointCloud cloud = parse("E N H\n1 2 3\n");
  EXPECT_EQ(cloud.points, (Points{{1, 2, 3}}));
  EXPECT_FALSE(cloud.lonlat_named);
}

TEST(TextReaderHeader, LongNamesWithExtraColumns) {
  const PointCloud cloud = parse("id\tLatitude\tLongitude\tAltitude\tintensity\n7\t47.5\t8.25\t410\t99\n");
  EXPECT_EQ(cloud.points, (Points{{8.25, 47.5, 410}}));
  EXPECT_TRUE(cloud.lonlat_named);
}

TEST(TextReaderHeader, CoordNamesAndSingleQuotes) {
  EXPECT_EQ(parse("'X_COORD' 'Y_COORD' 'Z_COORD'\n1 2 3\n").points, (Points{{1, 2, 3}}));
}

TEST(TextReaderHeader, AfterCommentsAndBlankLines) {
  TextReadStats stats;
  EXPECT_EQ(parse("# exported by survey\n\nx y z # names\n1 2 3\n", {}, &stats).points, (Points{{1, 2, 3}}));
  EXPECT_TRUE(stats.header);
  EXPECT_EQ(stats.lines, 4u);
  EXPECT_EQ(stats.skipped_lines, 3u);
}

TEST(TextReaderHeader, UnknownNamesAreAnErrorListingAcceptedNames) {
  const std::string message = error_of("a b c\n1 2 3\n");
  EXPECT_THAT(message, StartsWith("pts.xyz:1: header 'a b c' has no column named x, y, z"));
  EXPECT_THAT(message, HasSubstr("easting"));
  EXPECT_THAT(message, HasSubstr("northing"));
  EXPECT_THAT(message, HasSubstr("elevation"));
  EXPECT_THAT(message, HasSubstr("--columns"));
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(TextReaderHeader, PartlyNamedHeaderSaysWhatIsMissing) {
  EXPECT_THAT(error_of("x,y,value\n1,2,3\n"), StartsWith("pts.xyz:1: header 'x,y,value' has no column named z ("));
}

TEST(TextReaderHeader, TwoColumnsForOneCoordinateIsAnError) {
  EXPECT_THAT(error_of("x east y z\n1 2 3 4\n"), StartsWith("pts.xyz:1: header columns 1 and 2 both name x"));
}

TEST(TextReaderHeader, WordsInExtraColumnsDoNotMakeAHeader) {
  TextReadStats stats;
  EXPECT_EQ(parse("1 2 3 ground\n4 5 6 tree\n", {}, &stats).points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_FALSE(stats.header);
  EXPECT_EQ(parse("A1 1 2 3\nA2 4 5 6\n", columns(2, 3, 4)).points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderHeader, NamesAmongNumbersStillMakeAHeader) {
  TextReadStats stats;
  EXPECT_EQ(parse("1 x y z\n0 1 2 3\n", {}, &stats).points, (Points{{1, 2, 3}}));
  EXPECT_TRUE(stats.header);
}

TEST(TextReaderHeader, OnlyTheFirstLineCanBeAHeader) {
  EXPECT_EQ(error_of("1 2 3\nx y z\n"), "pts.xyz:2: field 1 'x' is not a number");
}

// ---------------------------------------------------------------- columns

TEST(TextReaderColumns, DefaultIsFirstThreeAndExtrasIgnored) {
  TextReadStats stats;
  EXPECT_EQ(parse("1 2 3 4 5\n6 7 8 x y\n", {}, &stats).points, (Points{{1, 2, 3}, {6, 7, 8}}));
  EXPECT_FALSE(stats.header);
  EXPECT_EQ(stats.columns, (std::array<int, 3>{1, 2, 3}));
}

TEST(TextReaderColumns, ByPositionWithExtraColumns) {
  TextReadStats stats;
  EXPECT_EQ(parse("17 1 2 3 extra\n18 4 5 6\n", columns(2, 3, 4), &stats).points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.columns, (std::array<int, 3>{2, 3, 4}));
}

TEST(TextReaderColumns, ByPositionInAnyOrder) {
  EXPECT_EQ(parse("10,20,30\n", columns(3, 1, 2)).points, (Points{{30, 10, 20}}));
}

TEST(TextReaderColumns, OverrideHeaderNamesButSkipHeader) {
  TextReadStats stats;
  EXPECT_EQ(parse("x y z w\n1 2 3 4\n", columns(2, 3, 4), &stats).points, (Points{{2, 3, 4}}));
  EXPECT_TRUE(stats.header);
  EXPECT_EQ(stats.columns, (std::array<int, 3>{2, 3, 4}));
}

TEST(TextReaderColumns, MakeAnUnknownHeaderUsable) {
  EXPECT_EQ(parse("a;b;c\n1;2;3\n", columns(1, 2, 3)).points, (Points{{1, 2, 3}}));
}

TEST(TextReaderColumns, LonLatNamesOfChosenColumnsAreNoted) {
  EXPECT_TRUE(parse("id lon lat h\n1 7 47 500\n", columns(2, 3, 4)).lonlat_named);
  EXPECT_FALSE(parse("id lon lat h\n1 7 47 500\n", columns(4, 1, 2)).lonlat_named);
}

TEST(TextReaderColumns, LineShorterThanChosenColumns) {
  EXPECT_EQ(error_of("1 2 3 4\n1 2 3\n", columns(2, 3, 4)), "pts.xyz:2: expected at least 4 columns, found 3");
}

TEST(TextReaderColumns, InvalidOptionsAreRejected) {
  EXPECT_EQ(error_of("1 2 3\n", columns(2, 2, 3)), "pts.xyz: invalid columns: column 2 is used twice");
  EXPECT_EQ(error_of("1 2 3\n", columns(0, 2, 3)), "pts.xyz: invalid columns: column numbers start at 1, got 0");
}

TEST(TextReaderColumnList, ParsesThreeNumbers) {
  EXPECT_EQ(tinopt::parse_column_list("2,3,4"), (std::array<int, 3>{2, 3, 4}));
  EXPECT_EQ(tinopt::parse_column_list(" 5, 1 ,12 "), (std::array<int, 3>{5, 1, 12}));
}

TEST(TextReaderColumnList, RejectsEverythingElse) {
  for (const char* spec : {"", "2,3", "2,3,4,5", "2,,3", "a,b,c", "2;3;4", "1.5,2,3", "2,3,4x", "2,3,"})
    EXPECT_THAT(column_list_error_of(spec), StartsWith("--columns '" + std::string(spec) + "': ")) << spec;
  EXPECT_EQ(column_list_error_of("0,1,2"), "--columns '0,1,2': column numbers start at 1, got 0");
  EXPECT_EQ(column_list_error_of("-1,2,3"), "--columns '-1,2,3': column numbers start at 1, got -1");
  EXPECT_EQ(column_list_error_of("2,3,2"), "--columns '2,3,2': column 2 is used twice");
}

// ---------------------------------------------------------------- format details

TEST(TextReaderFormat, FullLineAndTrailingComments) {
  TextReadStats stats;
  const PointCloud cloud = parse("# survey 2024\n1 2 3 # first\n  # indented\n4 5 6#tight\n", {}, &stats);
  EXPECT_EQ(cloud.points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.lines, 4u);
  EXPECT_EQ(stats.skipped_lines, 2u);
}

TEST(TextReaderFormat, CommentsInCommaSeparatedFile) {
  EXPECT_EQ(parse("# c\n1,2,3 # c\n4,5,6#c\n").points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderFormat, BlankLinesAreSkippedAndCounted) {
  TextReadStats stats;
  const PointCloud cloud = parse("\n\n1 2 3\n   \n\t\n4 5 6\n\n", {}, &stats);
  EXPECT_EQ(cloud.points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.lines, 7u);
  EXPECT_EQ(stats.points, 2u);
  EXPECT_EQ(stats.skipped_lines, 5u);
}

TEST(TextReaderFormat, CRLF) {
  EXPECT_EQ(parse("x,y,z\r\n1,2,3\r\n4,5,6\r\n").points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(parse("1 2 3\r\n\r\n4 5 6").points, (Points{{1, 2, 3}, {4, 5, 6}}));
}

TEST(TextReaderFormat, LastLineWithoutNewline) {
  TextReadStats stats;
  EXPECT_EQ(parse("1 2 3\n4 5 6", {}, &stats).points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.lines, 2u);
}

TEST(TextReaderFormat, Utf8BomIsSkipped) {
  TextReadStats stats;
  EXPECT_EQ(parse("\xEF\xBB\xBFx y z\n1 2 3\n", {}, &stats).points, (Points{{1, 2, 3}}));
  EXPECT_TRUE(stats.header);
  EXPECT_EQ(parse("\xEF\xBB\xBF" "1 2 3\n").points, (Points{{1, 2, 3}}));
}

TEST(TextReaderFormat, PtsCountLineIsSkipped) {
  TextReadStats stats;
  const PointCloud cloud = parse("2\n1 2 3 10 255 0 0\n4 5 6 12 0 255 0\n", {}, &stats);
  EXPECT_EQ(cloud.points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.skipped_lines, 1u);
  EXPECT_FALSE(stats.header);
}

TEST(TextReaderFormat, PtsCountLineThenCommas) {
  EXPECT_EQ(parse("# pts\n1\n1,2,3\n").points, (Points{{1, 2, 3}}));
}

TEST(TextReaderFormat, StatsAddUp) {
  TextReadStats stats;
  parse("x y z\n# c\n1 2 3\n\n4 5 6\n", {}, &stats);
  EXPECT_EQ(stats.lines, 5u);
  EXPECT_EQ(stats.points, 2u);
  EXPECT_EQ(stats.skipped_lines, 3u);
}

// ---------------------------------------------------------------- precision

TEST(TextReaderPrecision, UtmValuesAreBitExact) {
  const Vec3 p = parse("512345.678901 5412345.123456 123.456789012\n").points.at(0);
  EXPECT_EQ(p.x, 512345.678901);
  EXPECT_EQ(p.y, 5412345.123456);
  EXPECT_EQ(p.z, 123.456789012);
  double expected = 0;
  const char* text = "5412345.123456";
  std::from_chars(text, text + std::strlen(text), expected);
  EXPECT_EQ(std::memcmp(&p.y, &expected, sizeof expected), 0);
}

TEST(TextReaderPrecision, ShortestRoundTripSurvives) {
  const std::vector<double> values = {0.1, 0.30000000000000004, 1e-300, 5412345.1234567891, -0.0, 123456789.98765432};
  std::string text;
  for (double v : values) text += shortest(v) + "," + shortest(-v) + "," + shortest(v * 3) + "\n";
  const Points points = parse(text).points;
  ASSERT_EQ(points.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(points[i].x, values[i]);
    EXPECT_EQ(points[i].y, -values[i]);
    EXPECT_EQ(points[i].z, values[i] * 3);
  }
  EXPECT_TRUE(std::signbit(points[4].x));
}

// ---------------------------------------------------------------- errors

TEST(TextReaderErrors, FieldIsNotANumber) {
  EXPECT_EQ(error_of("1 2 3\n4 5 abc\n"), "pts.xyz:2: field 3 'abc' is not a number");
  EXPECT_EQ(error_of("1;2;3\n\n4;five;6\n"), "pts.xyz:3: field 2 'five' is not a number");
}

TEST(TextReaderErrors, TrailingGarbageAfterNumber) {
  EXPECT_EQ(error_of("1 2 1.5x\n"), "pts.xyz:1: field 3 '1.5x' is not a number");
  EXPECT_EQ(error_of("1,2x,3\n"), "pts.xyz:1: field 2 '2x' is not a number");
  EXPECT_EQ(error_of("1,2 7,3\n"), "pts.xyz:1: field 2 '2 7' is not a number");
  EXPECT_EQ(error_of("1 2 3\n1 2 3.4.5\n"), "pts.xyz:2: field 3 '3.4.5' is not a number");
}

TEST(TextReaderErrors, TooFewColumns) {
  EXPECT_EQ(error_of("1 2 3\n\n# c\n4 5\n"), "pts.xyz:4: expected at least 3 columns, found 2");
  EXPECT_EQ(error_of("1.5\n1 2 3\n"), "pts.xyz:1: expected at least 3 columns, found 1");
  EXPECT_EQ(error_of("7\n1 2 # short\n"), "pts.xyz:2: expected at least 3 columns, found 2");
}

TEST(TextReaderErrors, EmptyField) {
  EXPECT_EQ(error_of("1,2,3\n1,,3\n"), "pts.xyz:2: empty field 2");
  EXPECT_EQ(error_of("1;2;\n"), "pts.xyz:1: empty field 3");
  EXPECT_EQ(error_of("x,y,z\n, 2, 3\n"), "pts.xyz:2: empty field 1");
}

TEST(TextReaderErrors, NaNAndInfinity) {
  EXPECT_EQ(error_of("1 2 3\n1 2 nan\n"), "pts.xyz:2: z is NaN");
  EXPECT_EQ(error_of("inf 2 3\n"), "pts.xyz:1: x is infinite");
  EXPECT_EQ(error_of("1,2,3\n1,-Infinity,3\n"), "pts.xyz:2: y is infinite");
}

TEST(TextReaderErrors, OutOfRange) {
  EXPECT_EQ(error_of("1 2 1e999\n"), "pts.xyz:1: field 3 '1e999' is out of range");
}

TEST(TextReaderErrors, NoPoints) {
  EXPECT_EQ(error_of(""), "pts.xyz: no points found");
  EXPECT_EQ(error_of("# only a comment\n\n"), "pts.xyz: no points found");
  EXPECT_EQ(error_of("x y z\n"), "pts.xyz: no points found");
}

TEST(TextReaderErrors, LineNumbersCountBomCrlfAndBlankLines) {
  EXPECT_EQ(error_of("\xEF\xBB\xBF" "1 2 3\r\n\r\n4 5 6\r\n7 8\r\n"), "pts.xyz:4: expected at least 3 columns, found 2");
}

TEST(TextReaderErrors, MessageStaysOneLine) {
  EXPECT_EQ(error_of("1 2 \x01\r\x02\n"), "pts.xyz:1: field 3 '?\?\?' is not a number");
}

TEST(TextReaderErrors, OverlongLine) {
  EXPECT_THAT(error_of("1 2 3\n" + std::string(2 << 20, 'a')), StartsWith("pts.xyz:2: line longer than 1048576 bytes (1 MiB)"));
}

// ---------------------------------------------------------------- files

TEST(TextReaderFile, StreamedFileMatchesInMemoryParse) {
  const std::string text = varied_text(300000);
  ASSERT_GT(text.size(), std::size_t{3} * (4u << 20));  // several of the reader's 4 MiB blocks
  const TempFile file(text);
  TextReadStats file_stats, memory_stats;
  const PointCloud from_file = read_text_points(file.path(), {}, &file_stats);
  const PointCloud from_memory = parse_text_points(text, file.path(), {}, &memory_stats);
  EXPECT_EQ(from_file.points.size(), 300000u);
  EXPECT_TRUE(from_file.points == from_memory.points);  // no operator== printing of 300k points on failure
  EXPECT_EQ(file_stats.lines, memory_stats.lines);
  EXPECT_EQ(file_stats.points, 300000u);
  EXPECT_EQ(file_stats.skipped_lines, memory_stats.skipped_lines);
  EXPECT_EQ(file_stats.lines, file_stats.points + file_stats.skipped_lines);
  EXPECT_TRUE(file_stats.header);
}

// In runs (tiles plan): each run at least a run's worth, the cloud returned the rest; together the points of
// one read, in its order, with its stats.
TEST(TextReaderFile, InRunsTheRunsAndTheRestAreTheWholeRead) {
  const TempFile file(varied_text(1400000));
  TextReadStats whole_stats, run_stats;
  const PointCloud whole = read_text_points(file.path(), {}, &whole_stats);
  ASSERT_GT(whole.points.size(), tinopt::kPointRun);
  Points got;
  std::size_t runs = 0;
  const PointCloud rest = read_text_points(file.path(), {}, &run_stats, {}, [&](PointCloud& run) {
    ++runs;
    EXPECT_GE(run.points.size(), tinopt::kPointRun);
    got.insert(got.end(), run.points.begin(), run.points.end());
  });
  EXPECT_EQ(runs, whole.points.size() / tinopt::kPointRun);
  EXPECT_LT(rest.points.size(), tinopt::kPointRun);
  got.insert(got.end(), rest.points.begin(), rest.points.end());
  EXPECT_TRUE(got == whole.points);
  EXPECT_EQ(run_stats.points, whole_stats.points);
  EXPECT_EQ(run_stats.lines, whole_stats.lines);
  EXPECT_EQ(run_stats.skipped_lines, whole_stats.skipped_lines);
}

TEST(TextReaderFile, ErrorLineNumberIsRightAfterManyBlocks) {
  std::string text;
  for (int i = 0; i < 400000; ++i) text += "512345.125 5412345.5 " + std::to_string(i) + ".25\n";
  text += "1 oops 3\n";
  const TempFile file(text);
  EXPECT_EQ(read_error_of(file.path()), file.path() + ":400001: field 2 'oops' is not a number");
}

// Ceiling (text_reader.cpp kMaxLine): a 1 GiB line (a sparse file: no disk used) fails as soon as 1 MiB of it
// is buffered; a reader that kept reading would take the whole GiB, or loop with a full buffer.
TEST(TextReaderLimits, GigabyteLineFailsWithoutBeingBuffered) {
  const TempFile file("1 2 3\n");
  std::filesystem::resize_file(file.path(), std::uintmax_t{1} << 30);
  EXPECT_EQ(read_error_of(file.path()),
            file.path() + ":2: line longer than 1048576 bytes (1 MiB); is this a text point file?");
}

// Blank lines promise no points: the reservation is capped at one point per 6 bytes ("1 2 3\n").
TEST(TextReaderLimits, ReservationIsBoundedByWhatTheFileCanHold) {
  const std::string text = std::string(60000, '\n') + "1 2 3\n";
  EXPECT_LE(parse(text).points.capacity(), text.size() / 6 + 1);
  const TempFile file(text);
  EXPECT_LE(read_text_points(file.path(), {}).points.capacity(), text.size() / 6 + 1);
}

TEST(TextReaderFile, SmallFileWithoutFinalNewline) {
  const TempFile file("x y z\r\n1 2 3\r\n4 5 6");
  TextReadStats stats;
  EXPECT_EQ(read_text_points(file.path(), {}, &stats).points, (Points{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(stats.lines, 3u);
}

TEST(TextReaderFile, CannotOpen) {
  const std::string path = ::testing::TempDir() + "tinopt_no_such_dir/points.xyz";
  EXPECT_EQ(read_error_of(path), path + ": cannot open: " + std::strerror(ENOENT));
}

TEST(TextReaderFile, DirectoryCannotBeRead) {
  const std::string path = ::testing::TempDir();
  EXPECT_EQ(read_error_of(path), path + ": cannot read: " + std::strerror(EISDIR));
}

TEST(TextReaderFile, EmptyFileHasNoPoints) {
  const TempFile file("");
  EXPECT_EQ(read_error_of(file.path()), file.path() + ": no points found");
}

TEST(TextReaderFile, ProgressReportsGrowingFractionsOccasionally) {
  const std::string text = varied_text(300000);
  const TempFile file(text);
  std::vector<double> fractions;
  read_text_points(file.path(), {}, nullptr, [&](double f) { fractions.push_back(f); });
  ASSERT_GE(fractions.size(), 2u);
  EXPECT_LT(fractions.size(), 100u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_GT(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
}

}  // namespace
