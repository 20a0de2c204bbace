#include "pipeline/tile_files.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tinopt {
namespace {

static_assert(std::endian::native == std::endian::little, "the tile files are written as the memory holds them");

constexpr char kPointsMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'P', '1'};
constexpr char kShareMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'R', '3'};
constexpr char kConstraintsMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'C', '2'};
constexpr char kOriginalsMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'O', '1'};
constexpr int kMaxCells = 4096;

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_all(std::ostream& out, const std::vector<T>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

// Reads with the file's name and the byte offset in every error.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw Error(path + ": cannot open");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }
  std::uint64_t size() const { return size_; }
  std::uint64_t offset() { return static_cast<std::uint64_t>(in_.tellg()); }
  void seek(std::uint64_t at) { in_.seekg(static_cast<std::streamoff>(at)); }
  void bytes(void* to, std::uint64_t n, const char* what) {
    const std::uint64_t at = offset();
    if (n > size_ - std::min(size_, at)) fail(at, std::string("file ends inside ") + what);
    in_.read(static_cast<char*>(to), static_cast<std::streamsize>(n));
    if (!in_) fail(at, std::string("cannot read ") + what);
  }
  template <class T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }
  // n items of T must fit in what is left of the file: checked before the allocation.
  template <class T>
  std::vector<T> get_all(std::uint64_t n, const char* what) {
    if (n > (size_ - std::min(size_, offset())) / sizeof(T))
      fail(offset(), std::string("claims ") + std::to_string(n) + " " + what + ", more than the file holds");
    std::vector<T> v(n);
    bytes(v.data(), n * sizeof(T), what);
    return v;
  }
  void magic(const char (&m)[8], const char* kind) {
    char got[8];
    bytes(got, 8, "the header");
    if (std::memcmp(got, m, 8) != 0) fail(0, std::string("not a ") + kind);
  }
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw Error(path_ + ": byte " + std::to_string(at) + ": " + what);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

void finish(std::ofstream& out, AtomicFile& file) {
  out.flush();
  if (!out) throw Error(file.path() + ": cannot write (disk full?)");
  out.close();
  file.commit();
}

}  // namespace

void write_tile_points(const std::string& path, std::int64_t col, std::int64_t row, int cells,
                       const std::vector<std::uint64_t>& counts, const std::vector<Vec3>& points) {
  AtomicFile file(path, true);
  std::ofstream out(file.temp_path(), std::ios::binary);
  out.write(kPointsMagic, 8);
  put(out, col);
  put(out, row);
  put(out, static_cast<std::uint32_t>(cells));
  put_all(out, counts);
  static_assert(sizeof(Vec3) == 24);
  put_all(out, points);
  finish(out, file);
}

TilePointsHeader read_tile_header(const std::string& path) {
  Reader in(path);
  in.magic(kPointsMagic, "tinopt tile points file");
  TilePointsHeader h;
  h.col = in.get<std::int64_t>("the column");
  h.row = in.get<std::int64_t>("the row");
  const auto cells = in.get<std::uint32_t>("the cell count");
  if (cells == 0 || cells > kMaxCells) in.fail(in.offset() - 4, "bad cell count " + std::to_string(cells));
  h.cells = static_cast<int>(cells);
  h.counts = in.get_all<std::uint64_t>(std::uint64_t{cells} * cells, "cell counts");
  h.offsets.assign(h.counts.size() + 1, 0);
  for (std::size_t k = 0; k < h.counts.size(); ++k) {
    if (h.counts[k] > in.size() / sizeof(Vec3)) in.fail(0, "a cell claims more points than the file holds");
    h.offsets[k + 1] = h.offsets[k] + h.counts[k];
  }
  const std::uint64_t data = in.offset();
  if (h.offsets.back() * sizeof(Vec3) != in.size() - data)
    in.fail(data, "the cells hold " + std::to_string(h.offsets.back()) + " points, the file " +
                      std::to_string((in.size() - data) / sizeof(Vec3)));
  return h;
}

void read_tile_cells(const std::string& path, const TilePointsHeader& h, int cx0, int cy0, int cx1, int cy1,
                     std::uint64_t id_base, std::vector<Vec3>& points, std::vector<std::uint64_t>& ids) {
  cx0 = std::max(cx0, 0), cy0 = std::max(cy0, 0), cx1 = std::min(cx1, h.cells), cy1 = std::min(cy1, h.cells);
  if (cx0 >= cx1 || cy0 >= cy1) return;
  Reader in(path);
  const std::uint64_t data = 8 + 8 + 8 + 4 + h.counts.size() * 8;
  for (int cy = cy0; cy < cy1; ++cy) {
    // The cells of one row are contiguous in the file: one read per row.
    const std::uint64_t first = h.offsets[static_cast<std::size_t>(cy) * h.cells + cx0];
    const std::uint64_t last = h.offsets[static_cast<std::size_t>(cy) * h.cells + cx1];
    if (first == last) continue;
    in.seek(data + first * sizeof(Vec3));
    const std::size_t at = points.size();
    points.resize(at + (last - first));
    in.bytes(points.data() + at, (last - first) * sizeof(Vec3), "points");
    for (std::uint64_t k = first; k < last; ++k) ids.push_back(id_base + k);
  }
}

std::string tile_originals_path(const std::string& points_path) {
  return points_path.substr(0, points_path.size() - (points_path.ends_with(".bin") ? 4 : 0)) + ".lonlat";
}

void write_tile_originals(const std::string& path, const std::vector<Vec3>& points) {
  AtomicFile file(path, true);
  std::ofstream out(file.temp_path(), std::ios::binary);
  out.write(kOriginalsMagic, 8);
  put(out, static_cast<std::uint64_t>(points.size()));
  put_all(out, points);
  finish(out, file);
}

std::vector<Vec3> read_tile_originals(const std::string& path, const std::vector<std::uint64_t>& positions) {
  Reader in(path);
  in.magic(kOriginalsMagic, "tinopt tile originals file");
  const auto n = in.get<std::uint64_t>("the point count");
  if (n != (in.size() - 16) / sizeof(Vec3) || (in.size() - 16) % sizeof(Vec3) != 0)
    in.fail(8, "claims " + std::to_string(n) + " points, the file holds " + std::to_string((in.size() - 16) / sizeof(Vec3)));
  std::vector<Vec3> out(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (positions[k] >= n) in.fail(8, "no point " + std::to_string(positions[k]));
    in.seek(16 + positions[k] * sizeof(Vec3));
    in.bytes(&out[k], sizeof(Vec3), "a point");
  }
  return out;
}

void write_tile_share(const std::string& path, const TileShare& s) {
  AtomicFile file(path, true);
  std::ofstream out(file.temp_path(), std::ios::binary);
  out.write(kShareMagic, 8);
  put(out, static_cast<std::uint64_t>(s.ids.size()));
  for (std::size_t k = 0; k < s.ids.size(); ++k) {
    put(out, s.ids[k]);
    put(out, s.vertices[k]);
  }
  put(out, static_cast<std::uint8_t>(s.original.empty() ? 0 : 1));
  if (!s.original.empty()) put_all(out, s.original);
  for (const std::vector<Triangle>* t : {&s.delaunay, &s.optimized}) {
    put(out, static_cast<std::uint64_t>(t->size()));
    put_all(out, *t);
  }
  put(out, static_cast<std::uint64_t>(s.constrained.size()));
  put_all(out, s.constrained);
  put(out, static_cast<std::uint64_t>(s.breakline_edges.size()));
  put_all(out, s.breakline_edges);
  finish(out, file);
}

TileShare read_tile_share(const std::string& path) {
  Reader in(path);
  in.magic(kShareMagic, "tinopt tile result");
  TileShare s;
  const auto n = in.get<std::uint64_t>("the vertex count");
  struct Record {
    std::uint64_t id;
    Vec3 p;
  };
  static_assert(sizeof(Record) == 32);
  const std::vector<Record> records = in.get_all<Record>(n, "vertices");
  s.ids.reserve(n);
  s.vertices.reserve(n);
  for (const Record& r : records) s.ids.push_back(r.id), s.vertices.push_back(r.p);
  const std::uint64_t flag_at = in.offset();
  const auto has_original = in.get<std::uint8_t>("the originals flag");
  if (has_original > 1) in.fail(flag_at, "bad originals flag " + std::to_string(has_original));
  if (has_original) s.original = in.get_all<Vec3>(n, "original points");
  for (std::vector<Triangle>* t : {&s.delaunay, &s.optimized}) {
    const std::uint64_t at = in.offset();
    *t = in.get_all<Triangle>(in.get<std::uint64_t>("the triangle count"), "triangles");
    for (const Triangle& tri : *t)
      for (Index v : tri)
        if (v < 0 || static_cast<std::uint64_t>(v) >= n) in.fail(at, "a triangle names vertex " + std::to_string(v));
  }
  auto check = [&](std::uint64_t at, Index v) {
    if (v < 0 || static_cast<std::uint64_t>(v) >= n) in.fail(at, "an edge names vertex " + std::to_string(v));
  };
  std::uint64_t at = in.offset();
  s.constrained = in.get_all<std::array<Index, 2>>(in.get<std::uint64_t>("the constrained edge count"), "constrained edges");
  for (const auto& e : s.constrained) check(at, e[0]), check(at, e[1]);
  at = in.offset();
  s.breakline_edges = in.get_all<std::array<Index, 3>>(in.get<std::uint64_t>("the breakline edge count"), "breakline edges");
  for (const auto& e : s.breakline_edges) {
    check(at, e[0]), check(at, e[1]);
    if (e[2] < 0) in.fail(at, "a breakline edge names line " + std::to_string(e[2]));
  }
  if (in.offset() != in.size()) in.fail(in.offset(), "unexpected bytes after the edges");
  return s;
}

void write_tile_constraints(const std::string& path, const LineArrangement& a) {
  AtomicFile file(path, true);
  std::ofstream out(file.temp_path(), std::ios::binary);
  out.write(kConstraintsMagic, 8);
  put(out, static_cast<std::uint64_t>(a.breaklines));
  put(out, static_cast<std::uint64_t>(a.lines));
  put(out, static_cast<std::uint64_t>(a.vertices.size()));
  put_all(out, a.vertices);
  put_all(out, a.number);
  put_all(out, a.kind);
  put_all(out, a.sets_z);
  put_all(out, a.z_spread);
  put(out, static_cast<std::uint64_t>(a.line_vertex.size()));
  put_all(out, a.line_vertex);
  put_all(out, a.line_first);
  put(out, static_cast<std::uint64_t>(a.pieces.size()));
  for (const LineArrangement::Piece& p : a.pieces) {
    put(out, p.a), put(out, p.b), put(out, p.line);
    put(out, static_cast<std::uint8_t>(p.ring | p.has_z << 1));
  }
  finish(out, file);
}

LineArrangement read_tile_constraints(const std::string& path) {
  Reader in(path);
  in.magic(kConstraintsMagic, "tinopt tiles constraints file");
  LineArrangement a;
  a.breaklines = in.get<std::uint64_t>("the breakline count");
  a.lines = in.get<std::uint64_t>("the line count");
  if (a.breaklines > a.lines) in.fail(8, "more breaklines than lines");
  std::uint64_t at = in.offset();
  const auto nv = in.get<std::uint64_t>("the vertex count");
  // Every vertex takes 42 bytes: the count must fit the file before anything is allocated.
  if (nv > in.size() / 42 || nv > static_cast<std::uint64_t>(std::numeric_limits<Index>::max())) in.fail(at, "claims more vertices than the file holds");
  a.vertices = in.get_all<Vec3>(nv, "vertices");
  a.number = in.get_all<std::int64_t>(nv, "vertex numbers");
  a.kind = in.get_all<std::uint8_t>(nv, "vertex kinds");
  a.sets_z = in.get_all<std::uint8_t>(nv, "vertex z flags");
  a.z_spread = in.get_all<double>(nv, "crossing spreads");
  for (std::uint64_t v = 0; v < nv; ++v) {
    const Vec3& p = a.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) in.fail(at, "vertex " + std::to_string(v) + " is not finite");
    if (a.number[v] < 0 || a.kind[v] > LineArrangement::kCrossing || a.sets_z[v] > 1 || !(a.z_spread[v] >= 0))
      in.fail(at, "vertex " + std::to_string(v) + " has a bad number, kind, z flag or spread");
  }
  at = in.offset();
  const auto np = in.get<std::uint64_t>("the line point count");
  a.line_vertex = in.get_all<Index>(np, "line points");
  a.line_first = in.get_all<std::uint8_t>(np, "line point flags");
  for (std::uint64_t r = 0; r < np; ++r)
    if (a.line_vertex[r] < 0 || static_cast<std::uint64_t>(a.line_vertex[r]) >= nv || a.line_first[r] > 1)
      in.fail(at, "line point " + std::to_string(r) + " names vertex " + std::to_string(a.line_vertex[r]) + " of " +
                      std::to_string(nv));
  at = in.offset();
  const auto pieces = in.get<std::uint64_t>("the piece count");
  if (pieces > (in.size() - std::min(in.size(), in.offset())) / 13) in.fail(at, "claims more pieces than the file holds");
  a.pieces.resize(pieces);
  for (LineArrangement::Piece& p : a.pieces) {
    at = in.offset();
    p.a = in.get<Index>("a piece");
    p.b = in.get<Index>("a piece");
    p.line = in.get<std::uint32_t>("a piece's line");
    const auto flags = in.get<std::uint8_t>("a piece's flags");
    p.ring = flags & 1, p.has_z = flags & 2;
    if (p.a < 0 || p.b < 0 || static_cast<std::uint64_t>(p.a) >= nv || static_cast<std::uint64_t>(p.b) >= nv || p.a == p.b ||
        p.line >= a.lines || flags > 3 || p.ring != (p.line >= a.breaklines))
      in.fail(at, "a bad piece (vertices " + std::to_string(p.a) + " and " + std::to_string(p.b) + ", line " +
                      std::to_string(p.line) + ")");
  }
  if (in.offset() != in.size()) in.fail(in.offset(), "unexpected bytes after the pieces");
  return a;
}

}  // namespace tinopt
