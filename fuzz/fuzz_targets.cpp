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
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_vlr.h"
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

namespace {

// The LAZ decoder's view of a buffer that holds a file's bytes from `base` on (its point data).
class MemorySource final : public laz::ByteSource {
 public:
  MemorySource(std::string_view bytes, std::uint64_t base) : bytes_(bytes), base_(base) {}
  std::uint64_t size() const override { return base_ + bytes_.size(); }
  void read_at(std::uint64_t offset, void* buffer, std::size_t n, const std::string& what) const override {
    if (offset < base_ || offset - base_ > bytes_.size() || n > bytes_.size() - (offset - base_))
      throw Error("fuzz.laz: truncated inside " + what);
    std::memcpy(buffer, bytes_.data() + (offset - base_), n);
  }

 private:
  std::string_view bytes_;
  std::uint64_t base_;
};

template <class T>
T take(std::string_view& bytes) {
  T v{};
  if (bytes.size() < sizeof v) throw Error("fuzz.laz: too short");
  std::memcpy(&v, bytes.data(), sizeof v);
  bytes.remove_prefix(sizeof v);
  return v;
}

}  // namespace

// Without the LAS header, so that every mutation reaches the chunk table and the point decoders.
void laz_chunks(std::string_view bytes) {
  const auto record_length = take<std::uint16_t>(bytes);
  const auto point_count = take<std::uint32_t>(bytes);
  const auto vlr_length = take<std::uint16_t>(bytes);
  const auto point_data_offset = take<std::uint32_t>(bytes);
  if (bytes.size() < vlr_length) throw Error("fuzz.laz: too short for the VLR");
  // The LAS reader caps the count at the compressed bytes; here a smaller cap keeps each run fast.
  if (point_count > (1u << 20)) throw Error("fuzz.laz: more than 2^20 points");
  const auto* vlr_bytes = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const laz::LazVlr vlr = laz::parse_laz_vlr("fuzz.laz", vlr_bytes, vlr_length, 0, record_length);
  const MemorySource points(bytes.substr(vlr_length), point_data_offset);
  std::uint64_t sum = 0;  // reads every decoded byte, so ASan sees the whole record buffer
  laz::decode_laz_points("fuzz.laz", points, vlr, point_data_offset, points.size(), point_count, record_length, 1,
                         [&](std::uint64_t, const std::uint8_t* records, std::size_t n) {
                           for (std::size_t i = 0; i < n * record_length; ++i) sum += records[i];
                         });
  if (sum == 0xFFFFFFFFFFFFFFFFull) std::abort();  // never: keeps the loop from being optimised away
}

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

// The merge reads a share in two parts, the vertices and then the rest: each reader on its own, then the whole.
void tile_share(std::string_view bytes) {
  const std::string path = memory_file(bytes);
  for (const ShareParts parts : {ShareParts::Vertices, ShareParts::Triangles}) try {
      read_tile_share(path, parts);
    } catch (const Error&) {
    }
  read_tile_share(path);
}

void tile_constraints(std::string_view bytes) { read_tile_constraints(memory_file(bytes)); }

void pieces(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  read_pieces(in, "fuzz.pieces");
}

void manifest(std::string_view bytes) { parse_tile_job(std::string(bytes), "fuzz-job"); }

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {{"text", text},       {"las", las},          {"laz", laz},          {"laz_chunks", laz_chunks}, {"ply", ply},
                                          {"obj", obj},         {"off", off},          {"landxml", landxml},
                                          {"levels", levels},   {"classes", classes},  {"crs", crs},
                                          {"tile_points", tile_points}, {"tile_originals", tile_originals},
                                          {"tile_share", tile_share},   {"tile_constraints", tile_constraints},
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
