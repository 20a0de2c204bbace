#include "core/spill.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/tin.h"
#include "test_util.h"

namespace {

using tinopt::Parked;
using tinopt::Triangle;

std::vector<Triangle> triangles(std::size_t n) {
  std::vector<Triangle> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {static_cast<int>(i), static_cast<int>(3 * i + 1), -static_cast<int>(i)};
  return v;
}

// Sets TMPDIR for one test and puts the old value back.
class TmpdirVariable {
 public:
  explicit TmpdirVariable(const std::string& dir) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old, had_ = true;
    ::setenv("TMPDIR", dir.c_str(), 1);
  }
  ~TmpdirVariable() { had_ ? (void)::setenv("TMPDIR", old_.c_str(), 1) : (void)::unsetenv("TMPDIR"); }

 private:
  std::string old_;
  bool had_ = false;
};

TEST(Parked, GivesBackTheSameArrayFromAFileThatNobodySees) {
  const tinopt::test::TempDir dir;
  const TmpdirVariable tmp(dir.path.string());
  const std::vector<Triangle> original = triangles(300'001);
  Parked<Triangle> parked(original);
  EXPECT_TRUE(parked.on_disk());
  EXPECT_TRUE(std::filesystem::is_empty(dir.path));  // unlinked at once: nothing to clean up after a crash
  EXPECT_EQ(parked.take(), original);
}

TEST(Parked, StaysInMemoryWhenTheFileCannotBeMade) {
  const TmpdirVariable tmp("/nonexistent-tinopt-folder");
  const std::vector<Triangle> original = triangles(1000);
  Parked<Triangle> parked(original);
  EXPECT_FALSE(parked.on_disk());
  EXPECT_EQ(parked.take(), original);
}

TEST(Parked, StaysInMemoryWhenTheDiskIsFull) {
  tinopt::test::TempDir tmp;
  const tinopt::test::SmallDisk disk((tmp.path / "small").string(), "size=64k");
  if (!disk.error.empty()) GTEST_SKIP() << "cannot mount a small tmpfs: " << disk.error;
  const TmpdirVariable dir(disk.dir);
  const std::vector<Triangle> original = triangles(300'000);  // 3.6 MB: the write stops with ENOSPC
  Parked<Triangle> parked(original);
  EXPECT_FALSE(parked.on_disk());
  EXPECT_EQ(parked.take(), original);
  EXPECT_TRUE(std::filesystem::is_empty(disk.dir));
}

TEST(Parked, AnEmptyArrayComesBackEmpty) {
  Parked<Triangle> parked(std::vector<Triangle>{});
  EXPECT_TRUE(parked.take().empty());
}

TEST(ParkedTin, FreesTheArraysAndPutsTheSameOnesBack) {
  const tinopt::test::TempDir dir;
  const TmpdirVariable tmp(dir.path.string());
  tinopt::Tin tin;
  tin.triangles = triangles(200'000);
  tin.neighbours = triangles(200'000);
  std::reverse(tin.neighbours.begin(), tin.neighbours.end());
  for (int i = 0; i < 100'000; ++i) tin.vertices.push_back({i * 0.5, -i * 0.25, i * 1e-3});
  tin.crs = "EPSG:25832";
  const tinopt::Tin original = tin;
  for (bool with_vertices : {true, false}) {
    SCOPED_TRACE(with_vertices);
    tinopt::ParkedTin parked(tin, with_vertices);
    // Freed, not only emptied: the memory is what parking is for.
    EXPECT_EQ(tin.triangles.capacity(), 0u);
    EXPECT_EQ(tin.neighbours.capacity(), 0u);
    if (with_vertices) EXPECT_EQ(tin.vertices.capacity(), 0u);
    else EXPECT_EQ(tin.vertices, original.vertices);
    EXPECT_EQ(tin.crs, original.crs);
    parked.put_back(tin);
    EXPECT_EQ(tin.vertices, original.vertices);
    EXPECT_EQ(tin.triangles, original.triangles);
    EXPECT_EQ(tin.neighbours, original.neighbours);
  }
}

TEST(TinPair, KeepsOneTinInMemoryAndGivesBothBackAsTheyWere) {
  const tinopt::test::TempDir dir;
  const TmpdirVariable tmp(dir.path.string());
  tinopt::Tin a, b;
  a.triangles = triangles(150'000);
  a.neighbours = triangles(150'000);
  b.triangles = a.neighbours;  // another connectivity over the same vertices
  std::reverse(b.triangles.begin(), b.triangles.end());
  b.neighbours = a.triangles;
  for (int i = 0; i < 80'000; ++i) a.vertices.push_back({i * 0.5, -i * 0.25, i * 1e-3});
  b.vertices = a.vertices;
  const tinopt::Tin a0 = a, b0 = b;
  tinopt::TinPair lean(a, b, true);
  for (int k : {1, 0, 0, 1, 0}) {
    SCOPED_TRACE(k);
    const tinopt::Tin& in = lean.use(k);
    const tinopt::Tin& out = k == 0 ? b : a;
    EXPECT_EQ(&in, k == 0 ? &a : &b);
    EXPECT_EQ(in.vertices, a0.vertices);
    EXPECT_EQ(in.triangles, (k == 0 ? a0 : b0).triangles);
    EXPECT_EQ(in.neighbours, (k == 0 ? a0 : b0).neighbours);
    // The other one freed, not only emptied.
    EXPECT_EQ(out.vertices.capacity(), 0u);
    EXPECT_EQ(out.triangles.capacity(), 0u);
    EXPECT_EQ(out.neighbours.capacity(), 0u);
  }
  // Without `lean` both stay, and a TIN without vertices (the merge's optimised TIN) takes none from the other.
  tinopt::Tin c = a0, d = b0;
  tinopt::TinPair both(c, d, false);
  EXPECT_EQ(both.use(1).triangles, b0.triangles);
  EXPECT_EQ(c.triangles, a0.triangles);
  EXPECT_EQ(c.vertices, a0.vertices);
  tinopt::Tin e = a0, f;
  f.triangles = b0.triangles;
  tinopt::TinPair joined(e, f, true);
  EXPECT_EQ(joined.use(0).vertices, a0.vertices);
  EXPECT_EQ(f.triangles.capacity(), 0u);
  EXPECT_EQ(joined.use(1).vertices, a0.vertices);  // handed over
  EXPECT_EQ(f.triangles, b0.triangles);
  EXPECT_EQ(e.vertices.capacity(), 0u);
}

}  // namespace
