#include "fuzz_targets.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "contour/contour_pieces.h"
#include "core/error.h"
#include "pipeline/tile_files.h"
#include "pipeline/tiles.h"
#include "core/number_list.h"
#include "crs/crs.h"
#include "io/las_reader.h"
#include "io/text_reader.h"
#include "io/tin_io.h"

namespace tinopt::fuzz {
namespace {

// The LAS reader opens, stats and seeks a path: the bytes go to one reused memory file, named through /proc.
std::string memory_file(std::string_view bytes) {
  static const int fd = ::memfd_create("fuzz.las", 0);
  if (fd < 0 || ::ftruncate(fd, 0) != 0) {
    std::fprintf(stderr, "fuzz: memory file: %s\n", std::strerror(errno));
    std::abort();
  }
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (n <= 0) {
      std::fprintf(stderr, "fuzz: memory file: %s\n", std::strerror(errno));
      std::abort();
    }
    done += static_cast<std::size_t>(n);
  }
  return "/proc/self/fd/" + std::to_string(fd);
}

void tin(std::string_view bytes, TinFormat format, const char* name) {
  std::istringstream in{std::string(bytes)};
  read_tin(in, format, name);
}

}  // namespace

void text(std::string_view bytes) { parse_text_points(bytes, "fuzz.xyz", {}); }

void las(std::string_view bytes) {
  LasReadStats stats;
  read_las_points(memory_file(bytes), {}, &stats);
}

// The same call as las: the reader hands compressed records to io/laz/ through its ByteSource; own seeds.
void laz(std::string_view bytes) { las(bytes); }

void ply(std::string_view bytes) { tin(bytes, TinFormat::Ply, "fuzz.ply"); }
void obj(std::string_view bytes) { tin(bytes, TinFormat::Obj, "fuzz.obj"); }
void off(std::string_view bytes) { tin(bytes, TinFormat::Off, "fuzz.off"); }
void landxml(std::string_view bytes) { tin(bytes, TinFormat::LandXml, "fuzz.xml"); }

// The same calls apps/options.cpp makes for these options.
void levels(std::string_view bytes) { parse_number_list(bytes, "--levels", 0, "z1,z2,..."); }
void classes(std::string_view bytes) { parse_class_list(std::string(bytes)); }
void crs(std::string_view bytes) { crs_from_user_input(std::string(bytes)); }

void tile_points(std::string_view bytes) {
  const std::string path = memory_file(bytes);
  const TilePointsHeader h = read_tile_header(path);
  std::vector<Vec3> points;
  std::vector<std::uint64_t> ids;
  read_tile_cells(path, h, 0, 0, h.cells, h.cells, 0, points, ids);
}

void tile_originals(std::string_view bytes) { read_tile_originals(memory_file(bytes), {0}); }

void tile_share(std::string_view bytes) { read_tile_share(memory_file(bytes)); }

void pieces(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  read_pieces(in, "fuzz.pieces");
}

void manifest(std::string_view bytes) { parse_tile_job(std::string(bytes), "fuzz-job"); }

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {{"text", text},       {"las", las},          {"laz", laz},          {"ply", ply},
                                          {"obj", obj},         {"off", off},          {"landxml", landxml},
                                          {"levels", levels},   {"classes", classes},  {"crs", crs},
                                          {"tile_points", tile_points}, {"tile_originals", tile_originals},
                                          {"tile_share", tile_share},
                                          {"pieces", pieces},   {"manifest", manifest}};
  return all;
}

int one_input(void (*run)(std::string_view), const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace tinopt::fuzz
