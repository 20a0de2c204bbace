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
constexpr char kConstraintsMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'C', '4'};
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
    fits<T>(n, what);
    std::vector<T> v(n);
    bytes(v.data(), n * sizeof(T), what);
    return v;
  }
  // The same, or with keep false only checked and passed over.
  template <class T>
  std::vector<T> get_or_skip(bool keep, std::uint64_t n, const char* what) {
    if (keep) return get_all<T>(n, what);
    fits<T>(n, what);
    seek(offset() + n * sizeof(T));
    return {};
  }
  template <class T>
  void fits(std::uint64_t n, const char* what) {
    if (n > (size_ - std::min(size_, offset())) / sizeof(T))
      fail(offset(), std::string("claims ") + std::to_string(n) + " " + what + ", more than the file holds");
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

TileShare read_tile_share(const std::string& path, ShareParts parts) {
  Reader in(path);
  in.magic(kShareMagic, "tinopt tile result");
  const bool vertices = parts != ShareParts::Triangles, triangles = parts != ShareParts::Vertices;
  TileShare s;
  const auto n = in.get<std::uint64_t>("the vertex count");
  s.counts.vertices = n;
  struct Record {
    std::uint64_t id;
    Vec3 p;
  };
  static_assert(sizeof(Record) == 32);
  const std::uint64_t records_at = in.offset();
  const std::vector<Record> records = in.get_or_skip<Record>(vertices, n, "vertices");
  s.ids.reserve(records.size());
  s.vertices.reserve(records.size());
  for (const Record& r : records) {
    // The merge walks the shares' lists side by side, in id order.
    if (!s.ids.empty() && r.id <= s.ids.back())
      in.fail(records_at + s.ids.size() * sizeof(Record), "vertex ids not in increasing order");
    s.ids.push_back(r.id), s.vertices.push_back(r.p);
  }
  const std::uint64_t flag_at = in.offset();
  const auto has_original = in.get<std::uint8_t>("the originals flag");
  if (has_original > 1) in.fail(flag_at, "bad originals flag " + std::to_string(has_original));
  if (has_original) s.original = in.get_or_skip<Vec3>(vertices, n, "original points");
  for (auto [t, count] : {std::pair{&s.delaunay, &s.counts.delaunay}, std::pair{&s.optimized, &s.counts.optimized}}) {
    const std::uint64_t at = in.offset();
    *count = in.get<std::uint64_t>("the triangle count");
    *t = in.get_or_skip<Triangle>(triangles, *count, "triangles");
    for (const Triangle& tri : *t)
      for (Index v : tri)
        if (v < 0 || static_cast<std::uint64_t>(v) >= n) in.fail(at, "a triangle names vertex " + std::to_string(v));
  }
  auto check = [&](std::uint64_t at, Index v) {
    if (v < 0 || static_cast<std::uint64_t>(v) >= n) in.fail(at, "an edge names vertex " + std::to_string(v));
  };
  std::uint64_t at = in.offset();
  s.counts.constrained = in.get<std::uint64_t>("the constrained edge count");
  s.constrained = in.get_or_skip<std::array<Index, 2>>(triangles, s.counts.constrained, "constrained edges");
  for (const auto& e : s.constrained) check(at, e[0]), check(at, e[1]);
  at = in.offset();
  s.counts.breakline_edges = in.get<std::uint64_t>("the breakline edge count");
  s.breakline_edges = in.get_or_skip<std::array<Index, 3>>(triangles, s.counts.breakline_edges, "breakline edges");
  for (const auto& e : s.breakline_edges) {
    check(at, e[0]), check(at, e[1]);
    if (e[2] < 0) in.fail(at, "a breakline edge names line " + std::to_string(e[2]));
  }
  if (in.offset() != in.size()) in.fail(in.offset(), "unexpected bytes after the edges");
  return s;
}

namespace {

struct VertexRecord {
  Vec3 p;
  std::int64_t number;
  double z_spread;
  std::uint8_t kind, sets_z, made, zero;
  std::uint32_t line_points;
};
static_assert(sizeof(VertexRecord) == 48);
struct PieceRecord {
  Index a, b;
  std::uint32_t line;
  std::uint8_t flags, zero[3];
};
static_assert(sizeof(PieceRecord) == 16);
struct CellRecord {
  std::int64_t gx, gy;
  std::uint64_t first;
};
static_assert(sizeof(CellRecord) == 24);
struct RingRecord {
  std::uint32_t first, count;
};
static_assert(sizeof(RingRecord) == 8);
struct ReferenceRecord {
  double x, y;
  std::uint8_t inside, every_ring, zero[6];
};
static_assert(sizeof(ReferenceRecord) == 24);
constexpr std::uint64_t kConstraintsHeader = 8 + 8 * 8;

}  // namespace

void write_tile_constraints(const std::string& path, const LineArrangement& a, const LineCells& cells) {
  std::uint64_t entries = 0;
  for (const auto& [key, list] : cells.cells) entries += list.size();
  AtomicFile file(path, true);
  std::ofstream out(file.temp_path(), std::ios::binary);
  out.write(kConstraintsMagic, 8);
  for (std::uint64_t n : {std::uint64_t{a.breaklines}, std::uint64_t{a.lines}, std::uint64_t{a.vertices.size()},
                          std::uint64_t{a.pieces.size()}, std::uint64_t{cells.references.size()},
                          std::uint64_t{cells.always.size()}, std::uint64_t{cells.cells.size()}, entries})
    put(out, n);
  for (std::size_t v = 0; v < a.vertices.size(); ++v)
    put(out, VertexRecord{a.vertices[v], a.number[v], a.z_spread[v], a.kind[v], a.sets_z[v], a.made[v], 0, a.points_at[v]});
  for (const LineArrangement::Piece& p : a.pieces)
    put(out, PieceRecord{p.a, p.b, p.line, static_cast<std::uint8_t>(p.ring | p.has_z << 1), {0, 0, 0}});
  // Each ring's pieces: the lines come in order, so a ring's pieces follow one another.
  std::vector<RingRecord> rings(a.lines - a.breaklines, RingRecord{0, 0});
  for (std::size_t k = a.pieces.size(); k-- > 0;)
    if (a.pieces[k].ring) {
      RingRecord& r = rings[a.pieces[k].line - a.breaklines];
      r.first = static_cast<std::uint32_t>(k), ++r.count;
    }
  put_all(out, rings);
  for (const RingReference& r : cells.references)
    put(out, ReferenceRecord{r.p.x, r.p.y, static_cast<std::uint8_t>(r.inside), static_cast<std::uint8_t>(r.every_ring), {}});
  put_all(out, cells.always);
  std::uint64_t first = 0;
  for (const auto& [key, list] : cells.cells) {
    put(out, CellRecord{key.second, key.first, first});
    first += list.size();
  }
  for (const auto& [key, list] : cells.cells) put_all(out, list);
  finish(out, file);
}

struct ConstraintsFile::Impl {
  Reader in;
};

ConstraintsFile::ConstraintsFile(const std::string& path) : in_(new Impl{Reader(path)}) {
  Reader& in = in_->in;
  in.magic(kConstraintsMagic, "tinopt tiles constraints file");
  breaklines_ = in.get<std::uint64_t>("the breakline count");
  lines_ = in.get<std::uint64_t>("the line count");
  vertices_ = in.get<std::uint64_t>("the vertex count");
  pieces_ = in.get<std::uint64_t>("the piece count");
  references_ = in.get<std::uint64_t>("the count of tiles' reference points");
  const auto always = in.get<std::uint64_t>("the count of entries every tile inserts");
  cells_ = in.get<std::uint64_t>("the cell count");
  entries_ = in.get<std::uint64_t>("the cell entry count");
  if (breaklines_ > lines_) in.fail(8, "more breaklines than lines");
  // Each section must fit the file before its size is multiplied out, and together they must fill it.
  std::uint64_t left = in.size() - std::min(in.size(), kConstraintsHeader);
  auto section = [&](std::uint64_t n, std::uint64_t bytes, const char* what) {
    if (n > left / bytes) in.fail(8, std::string("claims more ") + what + " than the file holds");
    left -= n * bytes;
  };
  section(vertices_, sizeof(VertexRecord), "vertices");
  section(pieces_, sizeof(PieceRecord), "pieces");
  section(lines_ - breaklines_, sizeof(RingRecord), "rings");
  section(references_, sizeof(ReferenceRecord), "reference points");
  section(always, 4, "entries every tile inserts");
  section(cells_, sizeof(CellRecord), "cells");
  section(entries_, 4, "cell entries");
  if (left != 0) in.fail(kConstraintsHeader, "its counts do not add up to its size");
  if (vertices_ > static_cast<std::uint64_t>(std::numeric_limits<Index>::max()) || pieces_ >= kCellVertex)
    in.fail(8, "claims more vertices or pieces than an entry can name");
  vertex_at_ = kConstraintsHeader;
  piece_at_ = vertex_at_ + vertices_ * sizeof(VertexRecord);
  ring_at_ = piece_at_ + pieces_ * sizeof(PieceRecord);
  reference_at_ = ring_at_ + (lines_ - breaklines_) * sizeof(RingRecord);
  const std::uint64_t always_at = reference_at_ + references_ * sizeof(ReferenceRecord);
  cell_at_ = always_at + always * 4;
  entry_at_ = cell_at_ + cells_ * sizeof(CellRecord);
  in.seek(always_at);
  always_ = in.get_all<std::uint32_t>(always, "entries every tile inserts");
  for (std::uint32_t e : always_) check_entry(always_at, e);
}

ConstraintsFile::~ConstraintsFile() = default;

void ConstraintsFile::check_entry(std::uint64_t at, std::uint32_t e) const {
  if ((e & kCellVertex) ? (e & ~kCellVertex) >= vertices_ : e >= pieces_)
    in_->in.fail(at, "an entry names " + std::string(e & kCellVertex ? "vertex " : "piece ") +
                         std::to_string(e & ~kCellVertex) + ", which the file does not hold");
}

ConstraintsFile::Vertex ConstraintsFile::vertex(std::uint32_t v) {
  Reader& in = in_->in;
  const std::uint64_t at = vertex_at_ + std::uint64_t{v} * sizeof(VertexRecord);
  if (v >= vertices_) in.fail(at, "no vertex " + std::to_string(v));
  in.seek(at);
  const auto r = in.get<VertexRecord>("a vertex");
  if (!std::isfinite(r.p.x) || !std::isfinite(r.p.y) || !std::isfinite(r.p.z))
    in.fail(at, "vertex " + std::to_string(v) + " is not finite");
  if (r.number < 0 || r.kind > LineArrangement::kCrossing || r.sets_z > 1 || r.made > (r.line_points > 0) || r.zero != 0 ||
      !(r.z_spread >= 0))
    in.fail(at, "vertex " + std::to_string(v) + " has a bad number, kind, flag or spread");
  return {r.p, r.number, r.z_spread, r.kind, r.sets_z, r.made, r.line_points};
}

LineArrangement::Piece ConstraintsFile::piece(std::uint32_t k) {
  Reader& in = in_->in;
  const std::uint64_t at = piece_at_ + std::uint64_t{k} * sizeof(PieceRecord);
  if (k >= pieces_) in.fail(at, "no piece " + std::to_string(k));
  in.seek(at);
  const auto r = in.get<PieceRecord>("a piece");
  const LineArrangement::Piece p{r.a, r.b, r.line, (r.flags & 1) != 0, (r.flags & 2) != 0};
  if (p.a < 0 || p.b < 0 || static_cast<std::uint64_t>(p.a) >= vertices_ || static_cast<std::uint64_t>(p.b) >= vertices_ ||
      p.a == p.b || p.line >= lines_ || r.flags > 3 || r.zero[0] != 0 || r.zero[1] != 0 || r.zero[2] != 0 ||
      p.ring != (p.line >= breaklines_))
    in.fail(at, "a bad piece (vertices " + std::to_string(p.a) + " and " + std::to_string(p.b) + ", line " +
                    std::to_string(p.line) + ")");
  return p;
}

std::array<std::uint32_t, 2> ConstraintsFile::ring(std::uint64_t r) {
  Reader& in = in_->in;
  const std::uint64_t at = ring_at_ + r * sizeof(RingRecord);
  if (r >= lines_ - breaklines_) in.fail(at, "no ring " + std::to_string(r));
  in.seek(at);
  const auto rec = in.get<RingRecord>("a ring");
  if (rec.first > pieces_ || rec.count > pieces_ - rec.first)
    in.fail(at, "ring " + std::to_string(r) + " names pieces beyond the file");
  return {rec.first, rec.count};
}

RingReference ConstraintsFile::reference(std::uint64_t tile) {
  Reader& in = in_->in;
  const std::uint64_t at = reference_at_ + tile * sizeof(ReferenceRecord);
  if (tile >= references_) in.fail(at, "no reference point for tile " + std::to_string(tile));
  in.seek(at);
  const auto r = in.get<ReferenceRecord>("a reference point");
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || r.inside > 1 || r.every_ring > 1 ||
      std::any_of(std::begin(r.zero), std::end(r.zero), [](std::uint8_t b) { return b != 0; }))
    in.fail(at, "tile " + std::to_string(tile) + "'s reference point is not finite or has a bad flag");
  return {{r.x, r.y, 0}, r.inside == 1, r.every_ring == 1};
}

std::vector<std::uint32_t> ConstraintsFile::cell_at(std::uint64_t i, std::int64_t& gx, std::int64_t& gy) {
  Reader& in = in_->in;
  in.seek(cell_at_ + i * sizeof(CellRecord));
  const auto r = in.get<CellRecord>("a cell");
  gx = r.gx, gy = r.gy;
  return entries_of(i, r.first);
}

std::vector<std::uint32_t> ConstraintsFile::entries_of(std::uint64_t i, std::uint64_t first) {
  Reader& in = in_->in;
  const std::uint64_t at = cell_at_ + i * sizeof(CellRecord);
  in.seek(at + sizeof(CellRecord));
  const std::uint64_t end = i + 1 < cells_ ? in.get<CellRecord>("a cell").first : entries_;
  if (first > end || end > entries_) in.fail(at, "a cell's entries run out of order or beyond the file");
  const std::uint64_t entries = entry_at_ + first * 4;
  in.seek(entries);
  std::vector<std::uint32_t> list = in.get_all<std::uint32_t>(end - first, "cell entries");
  for (std::uint32_t e : list) check_entry(entries, e);
  return list;
}

std::vector<std::uint32_t> ConstraintsFile::cell(std::int64_t gx, std::int64_t gy) {
  Reader& in = in_->in;
  // Bisection over the cells ordered by (gy, gx); each probe must lie between the two that bound it.
  std::uint64_t lo = 0, hi = cells_;
  std::pair<std::int64_t, std::int64_t> low{std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min()};
  std::pair<std::int64_t, std::int64_t> high{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max()};
  const std::pair<std::int64_t, std::int64_t> want{gy, gx};
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    const std::uint64_t at = cell_at_ + mid * sizeof(CellRecord);
    in.seek(at);
    const auto r = in.get<CellRecord>("a cell");
    const std::pair<std::int64_t, std::int64_t> key{r.gy, r.gx};
    if (!(low < key && key < high)) in.fail(at, "the cells are not in order");
    if (key == want) return entries_of(mid, r.first);
    if (key < want) lo = mid + 1, low = key;
    else hi = mid, high = key;
  }
  return {};
}

void ConstraintsFile::Vertex::append_to(LineArrangement& a) const {
  a.vertices.push_back(p);
  a.number.push_back(number);
  a.kind.push_back(kind);
  a.sets_z.push_back(sets_z);
  a.z_spread.push_back(z_spread);
  a.points_at.push_back(line_points);
  a.made.push_back(made);
}

LineArrangement read_tile_constraints(const std::string& path) {
  ConstraintsFile f(path);
  LineArrangement a;
  a.breaklines = f.breaklines();
  a.lines = f.lines();
  for (std::uint32_t v = 0; v < f.vertices(); ++v) f.vertex(v).append_to(a);
  for (std::uint32_t k = 0; k < f.pieces(); ++k) a.pieces.push_back(f.piece(k));
  for (std::uint64_t r = 0; r < a.lines - a.breaklines; ++r) {
    const auto [first, count] = f.ring(r);
    for (std::uint32_t k = first; k < first + count; ++k)
      if (a.pieces[k].line != a.breaklines + r) throw Error(path + ": ring " + std::to_string(r) + " names a piece of another line");
  }
  for (std::uint64_t t = 0; t < f.references(); ++t) f.reference(t);
  std::pair<std::int64_t, std::int64_t> last{std::numeric_limits<std::int64_t>::min(), 0};
  for (std::uint64_t i = 0; i < f.cells(); ++i) {
    std::int64_t gx, gy;
    f.cell_at(i, gx, gy);
    if (i > 0 && !(last < std::pair{gy, gx})) throw Error(path + ": cell " + std::to_string(i) + " is out of order");
    last = {gy, gx};
  }
  return a;
}

}  // namespace tinopt
