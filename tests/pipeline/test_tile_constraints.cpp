// constraints.bin of a tiled job (pipeline/tile_files.h): the arrangement indexed by cell, read a record at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "pipeline/tile_files.h"
#include "test_util.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;

// Random crossing 3D and 2D ("draped") polylines far from the origin, a shared point and a ring.
LineArrangement some_lines(std::uint64_t seed) {
  Rng rng(seed);
  Constraints c;
  for (int k = 0; k < 10; ++k) {
    ConstraintLine l;
    for (int i = 0; i < 4; ++i) l.points.push_back({512000 + rng.uniform(0, 300), 5401000 + rng.uniform(0, 300), 80 + rng.uniform(0, 9)});
    l.has_z = k % 3 != 0;
    c.breaklines.push_back(l);
  }
  c.breaklines[4].points.push_back(c.breaklines[1].points[2]);
  c.boundary.push_back({{{512001, 5401001, 80}, {512299, 5401001, 80}, {512150, 5401299, 80}}, true, "ring"});
  c.draped = true;
  return arrange_lines(c, 20);
}

// Pieces and unused vertices spread over random cells (ordered by (gy, gx), some negative), some always.
LineCells some_cells(const LineArrangement& a, std::uint64_t seed) {
  Rng rng(seed);
  LineCells cells;
  for (std::uint32_t k = 0; k < a.pieces.size(); ++k) {
    if (rng.below(5) == 0) cells.always.push_back(k);
    for (std::uint32_t n = rng.below(4); n > 0; --n)
      cells.cells[{static_cast<std::int64_t>(rng.below(9)) - 4, static_cast<std::int64_t>(rng.below(9)) - 4}].push_back(k);
  }
  cells.cells[{7, -3}].push_back(kCellVertex | static_cast<std::uint32_t>(a.vertices.size() - 1));
  for (int t = 0; t < 3; ++t) cells.references.push_back({{512000 + rng.uniform(0, 300), 5401000 + rng.uniform(0, 300), 0}, rng.below(2) == 1});
  return cells;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }

std::string error_of(const fs::path& p) {
  try {
    read_tile_constraints(p.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TileConstraintsFile, EveryCellIsFoundAndTheWholeFileReadsBackAsTheArrangement) {
  test::TempDir tmp;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const LineArrangement a = some_lines(seed);
    const LineCells cells = some_cells(a, seed);
    const fs::path path = tmp / ("seed-" + std::to_string(seed));
    write_tile_constraints(path.string(), a, cells);
    const LineArrangement b = read_tile_constraints(path.string());
    EXPECT_EQ(b.breaklines, a.breaklines);
    EXPECT_EQ(b.lines, a.lines);
    ASSERT_EQ(b.vertices.size(), a.vertices.size());
    for (std::size_t v = 0; v < a.vertices.size(); ++v) {
      EXPECT_TRUE(b.vertices[v] == a.vertices[v]) << v;
      EXPECT_EQ(b.number[v], a.number[v]);
      EXPECT_EQ(b.kind[v], a.kind[v]);
      EXPECT_EQ(b.sets_z[v], a.sets_z[v]);
      EXPECT_EQ(b.z_spread[v], a.z_spread[v]);
    }
    ASSERT_EQ(b.pieces.size(), a.pieces.size());
    for (std::size_t k = 0; k < a.pieces.size(); ++k) {
      EXPECT_EQ(b.pieces[k].a, a.pieces[k].a);
      EXPECT_EQ(b.pieces[k].b, a.pieces[k].b);
      EXPECT_EQ(b.pieces[k].line, a.pieces[k].line);
      EXPECT_EQ(b.pieces[k].ring, a.pieces[k].ring);
      EXPECT_EQ(b.pieces[k].has_z, a.pieces[k].has_z);
    }
    // The line points come back by vertex: as many at each, and whether one made it.
    EXPECT_EQ(b.points_at, a.points_at);
    EXPECT_EQ(b.made, a.made);
    std::size_t at_shared = 0;
    for (std::uint32_t n : a.points_at) at_shared += n > 1;
    EXPECT_GE(at_shared, 1u);  // the shared point
    ConstraintsFile f(path.string());
    EXPECT_EQ(f.always(), cells.always);
    ASSERT_EQ(f.references(), cells.references.size());
    for (std::size_t t = 0; t < cells.references.size(); ++t) {
      const RingReference r = f.reference(t);
      EXPECT_TRUE(r.p.x == cells.references[t].p.x && r.p.y == cells.references[t].p.y) << t;
      EXPECT_EQ(r.inside, cells.references[t].inside) << t;
    }
    // The ring's pieces, and only those, by the ring table.
    const auto [first, count] = f.ring(0);
    std::size_t ring_pieces = 0;
    for (const LineArrangement::Piece& p : a.pieces) ring_pieces += p.ring;
    EXPECT_EQ(count, ring_pieces);
    for (std::uint32_t k = 0; k < a.pieces.size(); ++k) EXPECT_EQ(a.pieces[k].ring, k >= first && k < first + count) << k;
    for (const auto& [key, list] : cells.cells) EXPECT_EQ(f.cell(key.second, key.first), list) << key.second << " " << key.first;
    for (std::int64_t gy = -6; gy <= 8; ++gy)
      for (std::int64_t gx = -6; gx <= 6; ++gx)
        if (!cells.cells.count({gy, gx})) {
          EXPECT_TRUE(f.cell(gx, gy).empty());
        }
  }
}

TEST(TileConstraintsFile, ABadRecordIsRefusedWithTheFileAndItsByteOffset) {
  test::TempDir tmp;
  const LineArrangement a = some_lines(3);
  const fs::path good = tmp / "good.bin", bad = tmp / "bad.bin";
  write_tile_constraints(good.string(), a, some_cells(a, 3));
  const std::string b = bytes_of(good);
  ASSERT_EQ(error_of(good), "");
  const std::size_t vertices = 72, pieces = vertices + 48 * a.vertices.size();
  struct Case {
    std::string bytes, message;
  };
  std::string nan = b, entry = b, order = b, piece = b, ring = b, reference = b;
  const std::size_t rings = pieces + 16 * a.pieces.size(), references = rings + 8 * (a.lines - a.breaklines);
  const std::uint32_t too_many = static_cast<std::uint32_t>(a.pieces.size());
  ring.replace(rings + 4, 4, reinterpret_cast<const char*>(&too_many), 4);  // ring 0's piece count
  reference[references + 16] = 2;  // tile 0's inside flag
  const double not_a_number = std::nan("");
  nan.replace(vertices + 48 + 8, 8, reinterpret_cast<const char*>(&not_a_number), 8);  // vertex 1's y
  const std::uint32_t beyond = static_cast<std::uint32_t>(a.pieces.size());
  entry.replace(b.size() - 4, 4, reinterpret_cast<const char*>(&beyond), 4);  // the last cell entry
  auto count = [&](std::size_t at) {
    std::uint64_t n;
    std::memcpy(&n, b.data() + at, 8);
    return n;
  };
  const std::size_t cells_at = b.size() - 4 * count(64) - 24 * count(56);  // the cells, then their entries
  std::swap_ranges(order.begin() + cells_at, order.begin() + cells_at + 24, order.begin() + cells_at + 24);
  const std::int32_t itself = 0;
  piece.replace(pieces + 4, 4, reinterpret_cast<const char*>(&itself), 4);  // piece 0 from vertex 0 to vertex 0
  const Case cases[] = {{b.substr(0, b.size() - 4), "byte 8: claims more cell entries than the file holds"},
                        {b + "x", "byte 72: its counts do not add up to its size"},
                        {"TINOPTC3" + b.substr(8), "byte 0: not a tinopt tiles constraints file"},
                        {nan, "byte " + std::to_string(vertices + 48) + ": vertex 1 is not finite"},
                        {entry, "which the file does not hold"},
                        {order, "out of order"},
                        {piece, "byte " + std::to_string(pieces) + ": a bad piece (vertices 0 and 0"},
                        {ring, "byte " + std::to_string(rings) + ": ring 0 names pieces beyond the file"},
                        {reference, "byte " + std::to_string(references) + ": tile 0's reference point is not finite"}};
  for (const Case& c : cases) {
    write_bytes(bad, c.bytes);
    const std::string e = error_of(bad);
    EXPECT_NE(e.find(bad.string() + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e << "\nwanted: " << c.message;
  }
}

}  // namespace
}  // namespace tinopt
