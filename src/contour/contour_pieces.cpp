// Tile pieces of contours: cut by contour_pieces(), joined exactly by join_pieces(), stored by write_pieces().
#include "contour/contour_pieces.h"

#include <algorithm>
#include <bit>
#include <istream>
#include <ostream>
#include <unordered_map>
#include <utility>

#include "contour/contour_internal.h"
#include "core/error.h"
#include "core/number_list.h"

namespace tinopt {
namespace {

using EdgeIds = std::array<std::uint64_t, 2>;

std::string edge_name(const EdgeIds& e) {
  return "edge {" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + "}";
}

std::string level_name(std::size_t level_index, double level) {
  return "level " + format_number(level) + " (index " + std::to_string(level_index) + ")";
}

// A piece end: (level index, edge).
struct EndKey {
  std::size_t level_index;
  EdgeIds edge;
  friend bool operator==(const EndKey&, const EndKey&) = default;
};

struct EndKeyHash {
  std::size_t operator()(const EndKey& k) const {
    std::uint64_t h = k.level_index * 0x9e3779b97f4a7c15ull;
    h ^= k.edge[0] + 0xbf58476d1ce4e5b9ull + (h << 6) + (h >> 2);
    h ^= k.edge[1] + 0x94d049bb133111ebull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
         std::bit_cast<std::uint64_t>(a.z) == std::bit_cast<std::uint64_t>(b.z);
}

// IEEE total order of doubles as an unsigned key (-NaN < -inf < ... < -0 < +0 < ... < +inf < +NaN).
std::uint64_t order_key(double d) {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(d);
  return (b >> 63) ? ~b : b | (std::uint64_t{1} << 63);
}

// -1, 0, 1 comparing points by (x, y, z) in total order.
int compare(const Vec3& a, const Vec3& b) {
  for (auto [p, q] : {std::pair{a.x, b.x}, std::pair{a.y, b.y}, std::pair{a.z, b.z}}) {
    const std::uint64_t kp = order_key(p), kq = order_key(q);
    if (kp != kq) return kp < kq ? -1 : 1;
  }
  return 0;
}

bool less_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (const int c = compare(a[i], b[i]); c != 0) return c < 0;
  return a.size() < b.size();
}

// A ring (front() == back()) rotated to its lexicographically smallest rotation.
void canonical_ring(std::vector<Vec3>& p) {
  p.pop_back();
  const std::size_t n = p.size();
  std::size_t lo = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (compare(p[i], p[lo]) < 0) lo = i;
  std::size_t best = lo;
  // Only the (few) places where a ring touches itself at its smallest point can tie.
  for (std::size_t i = lo + 1; i < n; ++i) {
    if (compare(p[i], p[lo]) != 0) continue;
    for (std::size_t j = 1; j < n; ++j) {
      const int c = compare(p[(i + j) % n], p[(best + j) % n]);
      if (c != 0) {
        if (c < 0) best = i;
        break;
      }
    }
  }
  std::rotate(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(best), p.end());
  p.push_back(p.front());
}

}  // namespace

std::vector<ContourPiece> contour_pieces(const Tin& part, const std::vector<double>& levels,
                                         const std::vector<std::uint64_t>& vertex_ids, int threads) {
  if (vertex_ids.size() != part.vertices.size())
    throw Error("contour pieces: " + std::to_string(vertex_ids.size()) + " global vertex ids for " +
                std::to_string(part.vertices.size()) + " vertices");
  std::vector<ContourLine> lines = contour_detail::trace_curves(part, levels, {}, threads, true);
  auto global = [&](const std::array<Index, 2>& e) {
    const std::uint64_t a = vertex_ids[static_cast<std::size_t>(e[0])], b = vertex_ids[static_cast<std::size_t>(e[1])];
    return EdgeIds{std::min(a, b), std::max(a, b)};
  };
  std::vector<ContourPiece> out;
  out.reserve(lines.size());
  for (ContourLine& l : lines) {
    ContourPiece p;
    p.level_index = l.level_index;
    p.level = l.level;
    p.closed = l.closed;
    if (!l.closed) {
      p.from = global(l.from_edge);
      p.to = global(l.to_edge);
    }
    p.points = std::move(l.points);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<ContourLine> join_pieces(std::vector<ContourPiece> pieces, JoinReport* report) {
  const std::size_t n = pieces.size();
  JoinReport rep;
  rep.pieces = n;
  std::unordered_map<EndKey, std::size_t, EndKeyHash> starting, ending;
  starting.reserve(n);
  ending.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ContourPiece& p = pieces[i];
    if (p.points.empty())
      throw Error("contour pieces: a piece of " + level_name(p.level_index, p.level) + " has no points");
    if (p.closed) continue;
    if (!starting.emplace(EndKey{p.level_index, p.from}, i).second)
      throw Error("contour pieces: two pieces of " + level_name(p.level_index, p.level) + " start on " +
                  edge_name(p.from) + " (overlapping tiles?)");
    if (!ending.emplace(EndKey{p.level_index, p.to}, i).second)
      throw Error("contour pieces: two pieces of " + level_name(p.level_index, p.level) + " end on " +
                  edge_name(p.to) + " (overlapping tiles?)");
  }
  // next[i]: the piece that starts where piece i ends, or n.
  std::vector<std::size_t> next(n, n);
  std::vector<char> has_prev(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const ContourPiece& p = pieces[i];
    if (p.closed) continue;
    const auto it = starting.find(EndKey{p.level_index, p.to});
    if (it == starting.end()) {
      ++rep.loose_ends;
      rep.loose.push_back({p.level_index, p.level, p.to, p.points.back()});
      continue;
    }
    const ContourPiece& q = pieces[it->second];
    if (std::bit_cast<std::uint64_t>(q.level) != std::bit_cast<std::uint64_t>(p.level))
      throw Error("contour pieces: " + level_name(p.level_index, p.level) + " meets level " + format_number(q.level) +
                  " of the same index at " + edge_name(p.to));
    if (!same_bits(p.points.back(), q.points.front()))
      throw Error("contour pieces: two pieces of " + level_name(p.level_index, p.level) +
                  " disagree on the crossing of " + edge_name(p.to) + " (tiles of different TINs?)");
    next[i] = it->second;
    has_prev[it->second] = 1;
    ++rep.joins;
  }
  std::vector<ContourLine> out;
  std::vector<char> used(n, 0);
  auto emit = [&](std::size_t first, bool closed) {
    ContourLine line;
    line.level = pieces[first].level;
    line.level_index = pieces[first].level_index;
    line.closed = closed;
    std::size_t i = first;
    do {
      used[i] = 1;
      std::vector<Vec3>& pts = pieces[i].points;
      // The crossing shared with the previous piece is kept once.
      line.points.insert(line.points.end(), pts.begin() + (line.points.empty() ? 0 : 1), pts.end());
      std::vector<Vec3>().swap(pts);
      i = next[i];
    } while (i != n && i != first);
    contour_detail::clean(line.points, closed);
    if (line.points.empty()) return;
    if (closed) canonical_ring(line.points);
    out.push_back(std::move(line));
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (pieces[i].closed) {
      used[i] = 1;
      ContourLine line;
      line.level = pieces[i].level;
      line.level_index = pieces[i].level_index;
      line.closed = true;
      line.points = std::move(pieces[i].points);
      contour_detail::clean(line.points, true);
      if (line.points.empty()) continue;
      canonical_ring(line.points);
      out.push_back(std::move(line));
    } else if (!has_prev[i]) {
      ++rep.loose_ends;  // its start
      rep.loose.push_back({pieces[i].level_index, pieces[i].level, pieces[i].from, pieces[i].points.front()});
      emit(i, false);
    }
  }
  // What is left are chains that come back to their start: rings across seams.
  for (std::size_t i = 0; i < n; ++i)
    if (!used[i]) emit(i, true);
  std::sort(out.begin(), out.end(), [](const ContourLine& a, const ContourLine& b) {
    if (a.level_index != b.level_index) return a.level_index < b.level_index;
    if (less_points(a.points, b.points)) return true;
    if (less_points(b.points, a.points)) return false;
    return !a.closed && b.closed;
  });
  if (report) *report = rep;
  return out;
}

// ---- binary tile files ----

namespace {

constexpr char kMagic[8] = {'T', 'I', 'N', 'O', 'P', 'T', 'C', 'P'};
constexpr std::uint32_t kVersion = 1;

void put_u64(std::string& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u32(std::string& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f64(std::string& b, double d) { put_u64(b, std::bit_cast<std::uint64_t>(d)); }

class Reader {
 public:
  Reader(std::istream& in, const std::string& source) : in_(in), source_(source) {}

  [[noreturn]] void fail(const std::string& what, std::uint64_t at) const {
    throw Error(source_ + ": " + what + " at byte " + std::to_string(at));
  }
  std::uint64_t offset() const { return offset_; }

  void bytes(char* p, std::size_t n, const char* what) {
    in_.read(p, static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n)
      fail(std::string("truncated contour pieces file: ") + what + " cut off", offset_ + static_cast<std::uint64_t>(in_.gcount()));
    offset_ += n;
  }
  std::uint64_t u64(const char* what) {
    unsigned char b[8];
    bytes(reinterpret_cast<char*>(b), 8, what);
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | b[i];
    return v;
  }
  std::uint32_t u32(const char* what) {
    unsigned char b[4];
    bytes(reinterpret_cast<char*>(b), 4, what);
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | b[i];
    return v;
  }
  double f64(const char* what) { return std::bit_cast<double>(u64(what)); }
  bool at_end() { return in_.peek() == std::istream::traits_type::eof(); }

 private:
  std::istream& in_;
  const std::string& source_;
  std::uint64_t offset_ = 0;
};

}  // namespace

void write_pieces(std::ostream& out, const std::vector<ContourPiece>& pieces) {
  std::string b(kMagic, sizeof kMagic);
  put_u32(b, kVersion);
  put_u64(b, pieces.size());
  for (const ContourPiece& p : pieces) {
    put_u64(b, p.level_index);
    put_f64(b, p.level);
    b.push_back(p.closed ? 1 : 0);
    for (std::uint64_t v : {p.from[0], p.from[1], p.to[0], p.to[1]}) put_u64(b, v);
    put_u64(b, p.points.size());
    for (const Vec3& q : p.points) {
      put_f64(b, q.x);
      put_f64(b, q.y);
      put_f64(b, q.z);
    }
    if (b.size() >= (1u << 20)) {  // write in slices: a tile's pieces need not sit in memory twice
      out.write(b.data(), static_cast<std::streamsize>(b.size()));
      b.clear();
    }
  }
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  if (!out) throw Error("contour pieces: write failed");
}

std::vector<ContourPiece> read_pieces(std::istream& in, const std::string& source) {
  Reader r(in, source);
  char magic[sizeof kMagic];
  r.bytes(magic, sizeof magic, "magic");
  if (!std::equal(magic, magic + sizeof magic, kMagic)) r.fail("not a contour pieces file (no TINOPTCP magic)", 0);
  const std::uint32_t version = r.u32("version");
  if (version != kVersion)
    r.fail("contour pieces version " + std::to_string(version) + " (this build reads " + std::to_string(kVersion) + ")",
           r.offset() - 4);
  const std::uint64_t count = r.u64("piece count");
  if (count > kMaxPieces)
    r.fail(std::to_string(count) + " pieces, more than the limit " + std::to_string(kMaxPieces), r.offset() - 8);
  std::vector<ContourPiece> out;
  out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(count, 4096)));
  for (std::uint64_t i = 0; i < count; ++i) {
    ContourPiece p;
    p.level_index = static_cast<std::size_t>(r.u64("level index"));
    p.level = r.f64("level");
    char closed = 0;
    r.bytes(&closed, 1, "closed flag");
    if (closed != 0 && closed != 1)
      r.fail("closed flag " + std::to_string(static_cast<unsigned char>(closed)) + " of piece " + std::to_string(i) +
                 " (must be 0 or 1)",
             r.offset() - 1);
    p.closed = closed == 1;
    p.from[0] = r.u64("edge");
    p.from[1] = r.u64("edge");
    p.to[0] = r.u64("edge");
    p.to[1] = r.u64("edge");
    const std::uint64_t np = r.u64("point count");
    if (np == 0 || np > kMaxPiecePoints)
      r.fail(std::to_string(np) + " points in piece " + std::to_string(i) + " (1 to " + std::to_string(kMaxPiecePoints) +
                 ")",
             r.offset() - 8);
    // Grows with the points actually read, so a lying count fails at the end of the data, not in the allocator.
    p.points.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(np, 1 << 16)));
    for (std::uint64_t j = 0; j < np; ++j) {
      Vec3 q;
      q.x = r.f64("point");
      q.y = r.f64("point");
      q.z = r.f64("point");
      p.points.push_back(q);
    }
    out.push_back(std::move(p));
  }
  if (!r.at_end()) r.fail("bytes after the last of " + std::to_string(count) + " contour pieces", r.offset());
  return out;
}

}  // namespace tinopt
