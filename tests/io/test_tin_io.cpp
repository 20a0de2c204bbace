#include "io/tin_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#ifdef __linux__
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#include "core/error.h"

namespace fs = std::filesystem;
using namespace tinopt;

namespace {

const char* const kCrs =
    "PROJCRS[\"WGS 84 / UTM zone 32N\",\n    BASEGEOGCRS[\"WGS 84\"],\n    ID[\"EPSG\",32632]]";

std::string crs_on_one_line() {
  std::string s = kCrs;
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// An n x n grid of UTM-like points with random-bit heights and the awkward values at the corners.
Tin sample_tin(int n = 10) {
  Tin tin;
  std::mt19937_64 rng(42);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double z;
      do z = std::bit_cast<double>(rng()); while (!std::isfinite(z));
      tin.vertices.push_back({512345.678901234 + 0.1 * i, 5412345.123456789 + 0.3 * j, z});
    }
  tin.vertices[0].z = 0.1;
  tin.vertices[n - 1].z = 1e-300;
  tin.vertices[n * (n - 1)].z = -0.0;
  tin.vertices[n * n - 1].z = std::numeric_limits<double>::denorm_min();
  tin.vertices[1].x = -0.0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const Index a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      tin.triangles.push_back({a, b, c});
      tin.triangles.push_back({a, c, d});
    }
  tin.crs = kCrs;
  return tin;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same_geometry(const Tin& expected, const Tin& actual) {
  ASSERT_EQ(expected.vertices.size(), actual.vertices.size());
  for (std::size_t i = 0; i < expected.vertices.size(); ++i) {
    EXPECT_EQ(bits(expected.vertices[i].x), bits(actual.vertices[i].x)) << "vertex " << i;
    EXPECT_EQ(bits(expected.vertices[i].y), bits(actual.vertices[i].y)) << "vertex " << i;
    EXPECT_EQ(bits(expected.vertices[i].z), bits(actual.vertices[i].z)) << "vertex " << i;
  }
  EXPECT_EQ(expected.triangles, actual.triangles);
  EXPECT_EQ(actual.neighbours.size(), actual.triangles.size());
}

// Builds binary PLY data value by value in either byte order.
struct Bytes {
  std::string data;
  bool big_endian = false;
  Bytes& text(const std::string& s) {
    data += s;
    return *this;
  }
  template <class T>
  Bytes& put(T v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof v);
    data.append(b, sizeof v);
    return *this;
  }
};

Tin read_string(const std::string& data, TinFormat format, const std::string& name) {
  std::istringstream in(data);
  return read_tin(in, format, name);
}

std::string write_string(const Tin& tin, TinFormat format, bool ascii = false) {
  std::ostringstream out;
  write_tin(tin, out, format, TinWriteOptions{.ascii = ascii});
  return out.str();
}

// The message of the Error that reading `data` throws, or "" when it does not throw.
std::string read_error(const std::string& data, TinFormat format, const std::string& name) {
  try {
    read_string(data, format, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The unit square split along 0-2, the shape most hand-made files below describe.
void expect_square(const Tin& tin) {
  ASSERT_EQ(tin.vertices.size(), 4u);
  EXPECT_EQ(tin.vertices[0], (Vec3{0, 0, 1.5}));
  EXPECT_EQ(tin.vertices[1], (Vec3{1, 0, 2.25}));
  EXPECT_EQ(tin.vertices[2], (Vec3{1, 1, 3}));
  EXPECT_EQ(tin.vertices[3], (Vec3{0, 1, -4.5}));
  ASSERT_EQ(tin.triangles.size(), 2u);
  EXPECT_EQ(tin.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(tin.triangles[1], (Triangle{0, 2, 3}));
  ASSERT_EQ(tin.neighbours.size(), 2u);
  EXPECT_EQ(tin.neighbours[0], (Triangle{kNone, 1, kNone}));
  EXPECT_EQ(tin.neighbours[1], (Triangle{kNone, kNone, 0}));
}

const double kSquare[4][3] = {{0, 0, 1.5}, {1, 0, 2.25}, {1, 1, 3}, {0, 1, -4.5}};
const int kSquareFaces[2][3] = {{0, 1, 2}, {0, 2, 3}};

// A fresh folder per test under the system temp folder.
class TinIoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        "tinopt_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');  // parametrised tests have slashes in their names
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  static void spit(const std::string& p, const std::string& data) {
    std::ofstream(p, std::ios::binary) << data;
  }
  fs::path dir_;
};

}  // namespace

// ---- round trips ----

struct RoundTripCase {
  const char* name;
  const char* file;
  bool ascii;
  friend void PrintTo(const RoundTripCase& c, std::ostream* os) { *os << c.name; }
};

class TinIoRoundTrip : public TinIoFiles, public ::testing::WithParamInterface<RoundTripCase> {};

TEST_P(TinIoRoundTrip, FileIsBitExact) {
  const Tin tin = sample_tin();
  const std::string p = path(GetParam().file);
  write_tin(tin, p, TinWriteOptions{.ascii = GetParam().ascii});
  EXPECT_EQ(listing(), std::vector<std::string>{GetParam().file});  // no temporary left beside it
  const Tin back = read_tin(p);
  expect_same_geometry(tin, back);
  EXPECT_EQ(back.crs, crs_on_one_line());
  EXPECT_TRUE(std::signbit(back.vertices[1].x));
  EXPECT_NE(back.neighbours[0][0], kNone);  // neighbours are built: triangle 0 touches triangle 1
}

TEST_P(TinIoRoundTrip, StreamWithoutCrs) {
  Tin tin = sample_tin(3);
  tin.crs.clear();
  const TinFormat format = tin_format_from_path(GetParam().file);
  const std::string data = write_string(tin, format, GetParam().ascii);
  EXPECT_EQ(data.find("crs"), std::string::npos);
  const Tin back = read_string(data, format, GetParam().file);
  expect_same_geometry(tin, back);
  EXPECT_EQ(back.crs, "");
}

INSTANTIATE_TEST_SUITE_P(TinIo, TinIoRoundTrip,  // the prefix keeps --gtest_filter=TinIo* matching
                         ::testing::Values(RoundTripCase{"PlyBinary", "mesh.ply", false},
                                           RoundTripCase{"PlyAscii", "mesh.ply", true},
                                           RoundTripCase{"Obj", "mesh.obj", false},
                                           RoundTripCase{"Off", "mesh.off", false}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(TinIoPly, WritesStandardBinaryLayout) {
  const Tin tin = sample_tin(3);
  const std::string data = write_string(tin, TinFormat::Ply);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\n";
  ASSERT_EQ(data.compare(0, header.size(), header), 0) << data.substr(0, 80);
  const std::string tail =
      "element vertex 9\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 8\nproperty list uchar int vertex_indices\nend_header\n";
  const std::size_t body = data.find(tail);
  ASSERT_NE(body, std::string::npos);
  EXPECT_NE(data.find("\ncomment crs " + crs_on_one_line() + "\n"), std::string::npos);
  const std::size_t start = body + tail.size();
  EXPECT_EQ(data.size(), start + 9 * 24 + 8 * 13);
  // First x, little-endian byte by byte, then the first face record.
  const std::uint64_t x = bits(tin.vertices[0].x);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(static_cast<unsigned>(static_cast<unsigned char>(data[start + k])), (x >> (8 * k)) & 0xffu)
        << "byte " << k;
  const std::size_t face = start + 9 * 24;
  EXPECT_EQ(data[face], 3);
  EXPECT_EQ(data.substr(face + 1, 12), std::string("\0\0\0\0\1\0\0\0\4\0\0\0", 12));
}

TEST(TinIoPly, WritesAsciiHeader) {
  const std::string data = write_string(sample_tin(3), TinFormat::Ply, true);
  EXPECT_EQ(data.rfind("ply\nformat ascii 1.0\ncomment ", 0), 0u);
  EXPECT_NE(data.find("end_header\n512345.678901234 5412345.123456789 0.1\n"), std::string::npos);
  EXPECT_NE(data.find("\n3 0 1 4\n"), std::string::npos);
}

// ---- PLY files from other tools ----

TEST(TinIoPly, ReadsFloatVerticesWithExtraPropertiesAndElements) {
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\ncomment made by hand\nobj_info scanner 3\n"
      "element material 2\nproperty uchar ambient_red\nproperty float shininess\n"
      "element vertex 4\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float intensity\n"
      "element face 2\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
      "end_header\n");
  b.put<std::uint8_t>(7).put(0.5f).put<std::uint8_t>(9).put(0.25f);
  for (const auto& v : kSquare) {
    b.put(0.f).put(0.f).put(1.f);
    b.put(static_cast<float>(v[0])).put(static_cast<float>(v[1])).put(static_cast<float>(v[2]));
    b.put<std::uint8_t>(255).put<std::uint8_t>(128).put<std::uint8_t>(0).put(17.f);
  }
  for (const auto& f : kSquareFaces) {
    b.put<std::uint8_t>(1).put<std::uint8_t>(3);
    b.put<std::int32_t>(f[0]).put<std::int32_t>(f[1]).put<std::int32_t>(f[2]);
    b.put<std::uint8_t>(6);
    for (int k = 0; k < 6; ++k) b.put(0.5f);
  }
  b.put<std::int32_t>(0).put<std::int32_t>(1);
  expect_square(read_string(b.data, TinFormat::Ply, "meshlab.ply"));
}

TEST(TinIoPly, ReadsBigEndianWithNewTypeNames) {
  Bytes b;
  b.big_endian = true;
  b.text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\n"
      "property float64 x\nproperty float64 y\nproperty int16 label\nproperty float64 z\n"
      "property list uint8 float32 weights\n"
      "element face 2\nproperty list uint8 uint32 vertex_indices\nproperty uint16 region\nend_header\n");
  for (const auto& v : kSquare)
    b.put(v[0]).put(v[1]).put<std::int16_t>(-300).put(v[2]).put<std::uint8_t>(2).put(0.5f).put(0.25f);
  for (const auto& f : kSquareFaces)
    b.put<std::uint8_t>(3).put<std::uint32_t>(f[0]).put<std::uint32_t>(f[1]).put<std::uint32_t>(f[2])
        .put<std::uint16_t>(513);
  expect_square(read_string(b.data, TinFormat::Ply, "big.ply"));
}

TEST(TinIoPly, ReadsIntCountsAndIntegerCoordinates) {
  for (const char* types : {"int int", "uint uint", "int32 uint32", "ushort short"}) {
    SCOPED_TRACE(types);
    const bool is16 = std::string(types) == "ushort short";
    Bytes b;
    b.text(std::string("ply\nformat binary_little_endian 1.0\nelement vertex 4\n") +
           "property double x\nproperty double y\nproperty double z\n"
           "element face 2\nproperty list " + types + " vertex_indices\nend_header\n");
    for (const auto& v : kSquare) b.put(v[0]).put(v[1]).put(v[2]);
    for (const auto& f : kSquareFaces) {
      if (is16) b.put<std::uint16_t>(3).put<std::int16_t>(f[0]).put<std::int16_t>(f[1]).put<std::int16_t>(f[2]);
      else b.put<std::int32_t>(3).put<std::int32_t>(f[0]).put<std::int32_t>(f[1]).put<std::int32_t>(f[2]);
    }
    expect_square(read_string(b.data, TinFormat::Ply, "int.ply"));
  }
  // Integer coordinates (some scanners write millimetres as int) convert exactly.
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int x\nproperty uint y\n"
         "property char z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
  b.put<std::int32_t>(-5).put<std::uint32_t>(4000000000u).put<std::int8_t>(-7);
  b.put<std::int32_t>(1).put<std::uint32_t>(0).put<std::int8_t>(0);
  b.put<std::int32_t>(0).put<std::uint32_t>(1).put<std::int8_t>(0);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  const Tin tin = read_string(b.data, TinFormat::Ply, "int.ply");
  EXPECT_EQ(tin.vertices[0], (Vec3{-5, 4000000000.0, -7}));
}

TEST(TinIoPly, ReadsAsciiWithVertexIndexNameAndCrlf) {
  const std::string data =
      "ply\r\nformat ascii 1.0\r\ncomment crs LOCAL_CS[\"site grid\"]\r\n"
      "element vertex 4\r\nproperty float32 x\r\nproperty float32 y\r\nproperty float32 z\r\n"
      "property list uint8 float32 normal_list\r\n"
      "element material 1\r\nproperty list uchar uchar name\r\n"
      "element face 2\r\nproperty list uint8 int32 vertex_index\r\nproperty uchar red\r\nend_header\r\n"
      "0 0 1.5 3 0 0 1\r\n1 0 2.25 0\r\n1 1 3 3 0 0 1\r\n0 1 -4.5 0\r\n"
      "3 1 2 3\r\n"
      "3 0 1 2 200\r\n3 0 2 3 100\r\n";
  const Tin tin = read_string(data, TinFormat::Ply, "blender.ply");
  expect_square(tin);
  EXPECT_EQ(tin.crs, "LOCAL_CS[\"site grid\"]");
}

// ---- OBJ and OFF from other tools ----

TEST(TinIoObj, ReadsSlashesNegativeIndicesAndIgnoresTheRest) {
  const std::string data =
      "# exported by hand\nmtllib terrain.mtl\no terrain\n"
      "v 0 0 0\nv 2 0 0 1.0\nv 2 2 0 0.1 0.2 0.3\nv 0 2 0\nv +1 1 1e0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng ground\nusemtl dirt\ns off\n"
      "f 1 2 5\n"
      "f 2/1 3/2 5/3   # trailing comment\n"
      "f 3/1/1 4/2/1 5/3/1\n"
      "f -2//1 -5//1 -1//1\n";
  const Tin tin = read_string(data, TinFormat::Obj, "blender.obj");
  ASSERT_EQ(tin.vertices.size(), 5u);
  EXPECT_EQ(tin.vertices[4], (Vec3{1, 1, 1}));
  const std::vector<Triangle> expected{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(tin.triangles, expected);
  EXPECT_EQ(tin.neighbours.size(), 4u);
  EXPECT_EQ(tin.crs, "");
}

TEST(TinIoOff, ReadsCommentsCountsOnHeaderLineAndColours) {
  const std::string data =
      "# leading comment\n"
      "COFF 4 2 0   # counts on the header line\n"
      "# crs LOCAL_CS[\"site\"]\n"
      "0 0 1.5 255 0 0 255\n"
      "\n"
      "1 0 2.25 0 255 0 255  # trailing comment\n"
      "1 1 3 0 0 255 255\r\n"
      "# a comment between vertices\n"
      "0 1 -4.5 9 9 9 255\n"
      "3 0 1 2 255 0 0\n"
      "3 0 2 3\n";
  const Tin tin = read_string(data, TinFormat::Off, "colour.off");
  expect_square(tin);
  EXPECT_EQ(tin.crs, "LOCAL_CS[\"site\"]");
  // Counts on their own line after a comment, and no header keyword at all.
  expect_square(read_string("OFF\n# c\n\n4 2 5\n0 0 1.5\n1 0 2.25\n1 1 3\n0 1 -4.5\n3 0 1 2\n3 0 2 3\n",
                            TinFormat::Off, "plain.off"));
  expect_square(read_string("4 2 0\n0 0 1.5\n1 0 2.25\n1 1 3\n0 1 -4.5\n3 0 1 2\n3 0 2 3\n", TinFormat::Off,
                            "bare.off"));
}

// ---- errors ----

TEST(TinIoErrors, TruncatedBinaryPlyNamesByteOffset) {
  const Tin tin = sample_tin(3);  // 9 vertices, 8 faces
  const std::string data = write_string(tin, TinFormat::Ply);
  const std::size_t body = data.find("end_header\n") + 11;
  EXPECT_EQ(read_error(data.substr(0, data.size() - 5), TinFormat::Ply, "mesh.ply"),
            "mesh.ply: byte " + std::to_string(body + 9 * 24 + 7 * 13) + ": unexpected end of file in face 7");
  EXPECT_EQ(read_error(data.substr(0, body + 100), TinFormat::Ply, "mesh.ply"),
            "mesh.ply: byte " + std::to_string(body + 4 * 24) + ": unexpected end of file in vertex 4");
}

TEST(TinIoErrors, QuadFacesAreRefused) {
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
         "property double z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n");
  for (const auto& v : kSquare) b.put(v[0]).put(v[1]).put(v[2]);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  const std::size_t at = b.data.size();
  b.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(3);
  EXPECT_EQ(read_error(b.data, TinFormat::Ply, "quad.ply"),
            "quad.ply: byte " + std::to_string(at) + ": face 1 has 4 corners; only triangles are supported");
  EXPECT_EQ(read_error("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n# comment\nf 1 2 3 4\n", TinFormat::Obj, "quad.obj"),
            "quad.obj:6: face has 4 corners; only triangles are supported");
  EXPECT_EQ(read_error("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", TinFormat::Off, "quad.off"),
            "quad.off:7: face 0 has 4 corners; only triangles are supported");
  EXPECT_EQ(read_error("v 0 0 0\nv 1 0 0\nf 1 2\n", TinFormat::Obj, "two.obj"),
            "two.obj:3: face has 2 corners; only triangles are supported");
}

TEST(TinIoErrors, VertexIndexOutOfRange) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n3 0 1 9\n";
  EXPECT_EQ(read_error(ply, TinFormat::Ply, "m.ply"),
            "m.ply:13: face 0 refers to vertex 9 but there are only 3 vertices");
  EXPECT_EQ(read_error("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 4\n", TinFormat::Obj, "m.obj"),
            "m.obj:4: face refers to vertex 4 but there are only 3 vertices");
  EXPECT_EQ(read_error("v 0 0 0\nv 1 0 0\nf -3 1 2\nv 1 1 0\n", TinFormat::Obj, "m.obj"),
            "m.obj:3: face corner -3 refers before the first vertex");
  EXPECT_EQ(read_error("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n", TinFormat::Obj, "m.obj"),
            "m.obj:4: bad face corner '0' (expected a vertex number from 1)");
  EXPECT_EQ(read_error("OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 -1\n", TinFormat::Off, "m.off"),
            "m.off:6: face 0 refers to vertex -1 but there are only 3 vertices");
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n");
  for (int k = 0; k < 9; ++k) b.put(0.f);
  const std::size_t at = b.data.size();
  b.put<std::uint8_t>(3).put<std::uint32_t>(0).put<std::uint32_t>(1).put<std::uint32_t>(4000000000u);
  EXPECT_EQ(read_error(b.data, TinFormat::Ply, "m.ply"),
            "m.ply: byte " + std::to_string(at) +
                ": face 0 refers to vertex 4000000000 but there are only 3 vertices");
}

TEST(TinIoErrors, NonFiniteCoordinates) {
  EXPECT_EQ(read_error("v 0 0 0\nv nan 0 0\n", TinFormat::Obj, "n.obj"),
            "n.obj:2: bad vertex: coordinate is not a finite number");
  EXPECT_EQ(read_error("OFF\n1 0 0\n0 inf 0\n", TinFormat::Off, "n.off"),
            "n.off:3: bad vertex 0: coordinate is not a finite number");
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
         "property double z\nend_header\n");
  b.put(0.0).put(0.0).put(0.0);
  const std::size_t at = b.data.size();
  b.put(1.0).put(std::numeric_limits<double>::quiet_NaN()).put(0.0);
  EXPECT_EQ(read_error(b.data, TinFormat::Ply, "n.ply"),
            "n.ply: byte " + std::to_string(at) + ": vertex 1 has a coordinate that is not a finite number");
}

TEST(TinIoErrors, BadHeaders) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  auto ply = [](const std::string& text) { return read_error(text, TinFormat::Ply, "h.ply"); };
  EXPECT_EQ(ply("solid cube\n"), "h.ply: not a PLY file (the first line is not 'ply')");
  EXPECT_EQ(ply("ply\nformat binary_middle_endian 1.0\n"),
            "h.ply:2: unsupported PLY format 'binary_middle_endian' (expected ascii, binary_little_endian or "
            "binary_big_endian)");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelemnt vertex 3\n"), "h.ply:3: bad PLY header line 'elemnt vertex 3'");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex -3\n"), "h.ply:3: bad PLY header line 'element vertex -3'");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\n"),
            "h.ply:4: unknown PLY property type 'float128'");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n"),
            "h.ply:3: the PLY vertex element has no scalar 'z' property");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"),
            "h.ply:5: unexpected end of file in the PLY header (no end_header line)");
  EXPECT_EQ(ply("ply\nelement vertex 0\n" + xyz + "end_header\n"), "h.ply:6: the PLY header has no format line");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 0\n" + xyz +
                "element face 1\nproperty int vertex_indices\nend_header\n"),
            "h.ply:7: the PLY face element has no vertex_indices list");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 4000000000\n" + xyz + "end_header\n"),
            "h.ply:3: too many vertices (4000000000) for 32-bit indices");
  EXPECT_EQ(read_error("OFF BINARY\n", TinFormat::Off, "b.off"), "b.off:1: binary OFF is not supported");
  EXPECT_EQ(read_error("4OFF\n", TinFormat::Off, "b.off"),
            "b.off:1: unsupported OFF variant '4OFF' (only 3D vertices are supported)");
  EXPECT_EQ(read_error("OFF\n3 1 0\n0 0 0\n", TinFormat::Off, "b.off"),
            "b.off:3: unexpected end of file in vertex 1");
}

TEST(TinIoErrors, HugeCountsInSmallFilesFailCleanly) {
  // Two billion vertices fit 32-bit indices, but not in this file: an error, not a 48 GB allocation.
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\n"
         "property double y\nproperty double z\nelement face 700000000\n"
         "property list uchar int vertex_indices\nend_header\n");
  b.put(1.0).put(2.0).put(3.0);
  const std::size_t end = b.data.size();
  EXPECT_EQ(read_error(b.data, TinFormat::Ply, "huge.ply"),
            "huge.ply: byte " + std::to_string(end) + ": unexpected end of file in vertex 1");
  EXPECT_EQ(read_error("OFF\n2000000000 700000000 0\n0 0 0\n", TinFormat::Off, "huge.off"),
            "huge.off:3: unexpected end of file in vertex 1");
  EXPECT_EQ(read_error("ply\nformat ascii 1.0\nelement junk 18446744073709551615\nproperty uchar a\n"
                       "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n1\n",
                       TinFormat::Ply, "junk.ply"),
            "junk.ply:10: unexpected end of file in junk 1");
}

// Found by fuzz_ply: a list counted by a float (2.8e29 items) was converted to an integer out of range.
TEST(TinIoErrors, PlyListCountTypeMustBeAnInteger) {
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
         "property double z\nproperty list float int normals\nend_header\n");
  b.put(1.0).put(2.0).put(3.0).put(2.8e29f);
  EXPECT_EQ(read_error(b.data, TinFormat::Ply, "f.ply"), "f.ply:7: PLY list count type 'float' is not an integer type");
}

// Ceiling (ply.cpp kMaxHeaderBytes): a PLY header runs to at most 1 MiB.
TEST(TinIoLimits, PlyHeaderOverOneMebibyteFails) {
  std::string header = "ply\nformat ascii 1.0\n";
  while (header.size() <= (1u << 20)) header += "element e 0\n";
  const std::string message = read_error(header + "end_header\n", TinFormat::Ply, "long.ply");
  EXPECT_THAT(message, ::testing::MatchesRegex("long\\.ply:[0-9]+: PLY header longer than 1048576 bytes .*"));
}

// A stream that cannot seek, like a pipe: the reader cannot know the size in advance.
class PipeBuf : public std::streambuf {
 public:
  explicit PipeBuf(std::string data) : data_(std::move(data)) {}

 protected:
  int_type underflow() override {
    if (pos_ >= data_.size()) return traits_type::eof();
    chunk_ = data_[pos_++];  // one byte at a time exercises every refill path
    setg(&chunk_, &chunk_, &chunk_ + 1);
    return traits_type::to_int_type(chunk_);
  }

 private:
  std::string data_;
  std::size_t pos_ = 0;
  char chunk_ = 0;
};

TEST(TinIoErrors, UnseekableStreams) {
  const Tin tin = sample_tin(4);
  PipeBuf good(write_string(tin, TinFormat::Ply));
  std::istream in(&good);
  expect_same_geometry(tin, read_tin(in, TinFormat::Ply, "pipe.ply"));

  PipeBuf huge(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n");
  std::istream in2(&huge);
  EXPECT_THROW(read_tin(in2, TinFormat::Ply, "pipe.ply"), Error);
}

TEST(TinIoErrors, NonManifoldMeshReportsBuildNeighbours) {
  // Three triangles on the edge 1-2: build_neighbours refuses it and the message names the file.
  const std::string data = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\nf 2 4 3\nf 3 2 5\n";
  const std::string msg = read_error(data, TinFormat::Obj, "fan.obj");
  EXPECT_EQ(msg.rfind("fan.obj: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("edge (1, 2)"), std::string::npos) << msg;
}

TEST(TinIoErrors, MalformedInputNeverCrashes) {
  // Every strict prefix of a binary PLY is an error; byte-level damage is an error or a valid TIN.
  const Tin tin = sample_tin(3);
  const std::string data = write_string(tin, TinFormat::Ply);
  for (std::size_t n = 0; n < data.size(); ++n)
    EXPECT_NE(read_error(data.substr(0, n), TinFormat::Ply, "p.ply"), "") << "prefix " << n;
  for (const auto& [format, ascii] : {std::pair{TinFormat::Ply, false}, std::pair{TinFormat::Ply, true},
                                      std::pair{TinFormat::Obj, false}, std::pair{TinFormat::Off, false}}) {
    const std::string good = write_string(tin, format, ascii);
    for (std::size_t n = 0; n < good.size(); ++n) {
      read_error(good.substr(0, n), format, "fuzz");  // only an Error may come out; anything else fails the test
      for (char c : {'\0', '\xff', '\n', '9', '-', ' '}) {
        std::string bad = good;
        bad[n] = c;
        read_error(bad, format, "fuzz");
      }
    }
  }
}

// ---- file handling ----

TEST_F(TinIoFiles, FormatFromExtension) {
  EXPECT_EQ(tin_format_from_path("a/b/Mesh.PLY"), TinFormat::Ply);
  EXPECT_EQ(tin_format_from_path("mesh.Obj"), TinFormat::Obj);
  EXPECT_EQ(tin_format_from_path("x.y/mesh.off"), TinFormat::Off);
  const std::string p = path("cloud.xyz");
  try {
    read_tin(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), p + ": unknown TIN format '.xyz' (use .ply, .obj, .off or .xml; "
                                  ".gpkg, .shp, .fgb or .geojson for polygons, output only)");
  }
  EXPECT_THROW(write_tin(sample_tin(3), p), Error);
  EXPECT_THROW(write_tin(sample_tin(3), path("noext")), Error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(TinIoFiles, MissingFileNamesIt) {
  const std::string p = path("absent.ply");
  try {
    read_tin(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p + ": cannot open", 0), 0u) << e.what();
  }
}

// Ceiling (tin_io.cpp kMaxLine): a 1 GiB line (a sparse file of NUL bytes) stops the text TIN readers after
// 64 MiB; OBJ reads lines directly, LandXML through its character stream.
TEST_F(TinIoFiles, GigabyteLineFailsAfter64MiB) {
  for (const char* name : {"long.obj", "long.xml"}) {
    const std::string p = path(name);
    spit(p, "# first line\n");
    std::filesystem::resize_file(p, std::uintmax_t{1} << 30);
    try {
      read_tin(p);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), p + ":2: line longer than 67108864 bytes (not a text file?)");
    }
  }
}

TEST_F(TinIoFiles, ExistingOutputNeedsOverwrite) {
  const std::string p = path("mesh.obj");
  spit(p, "original");
  EXPECT_THROW(write_tin(sample_tin(3), p), Error);
  EXPECT_EQ(slurp(p), "original");
  write_tin(sample_tin(3), p, TinWriteOptions{.overwrite = true});
  expect_same_geometry(sample_tin(3), read_tin(p));
  EXPECT_EQ(listing(), std::vector<std::string>{"mesh.obj"});
}

TEST_F(TinIoFiles, FailedWriteLeavesNothing) {
  Tin tin = sample_tin(3);
  tin.triangles[5][1] = 42;  // refused while writing, after the temporary file was created
  const std::string p = path("bad.ply");
  try {
    write_tin(tin, p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), p + ": cannot write triangle 5: it refers to vertex 42 of 9");
  }
  EXPECT_TRUE(listing().empty());
  // With overwrite, a failed write keeps the old file intact.
  spit(p, "old");
  EXPECT_THROW(write_tin(tin, p, TinWriteOptions{.overwrite = true}), Error);
  EXPECT_EQ(slurp(p), "old");
  EXPECT_EQ(listing(), std::vector<std::string>{"bad.ply"});
}

#ifdef __linux__
TEST_F(TinIoFiles, DiskFullIsDetectedAndLeavesNothing) {
  // A file-size limit makes write() fail as on a full disk; done in a child so the limit stays there.
  const Tin tin = sample_tin(100);  // about 500 KB of binary PLY
  const std::string p = path("full.ply");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      write_tin(tin, p);
    } catch (const Error& e) {
      code = std::string(e.what()).rfind(p + ": write failed", 0) == 0 ? 0 : 2;
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error, 2: wrong message, 3: other exception";
  EXPECT_TRUE(listing().empty());
}
#endif
