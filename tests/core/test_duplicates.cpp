#include <gtest/gtest.h>

#include "triangulate/delaunay.h"
#include "core/duplicates.h"
#include "core/error.h"
#include "core/validate.h"

namespace tinopt {
namespace {

// Five points with a square's corners; corner (0,0) appears three times, (1,1) twice. The first height of
// each is neither the smallest nor the largest, so first, min and max all give different heights.
std::vector<Vec3> points_with_duplicates() {
  return {{0, 0, 2}, {1, 0, 0}, {1, 1, 6}, {0, 0, 4}, {0, 1, 0}, {1, 1, 7}, {0, 0, 1}, {0.5, 0.4, 3}, {1, 1, 5}};
}

double z_at(const Tin& tin, double x, double y) {
  for (const Vec3& v : tin.vertices)
    if (v.x == x && v.y == y) return v.z;
  ADD_FAILURE() << "no vertex at " << x << "," << y;
  return 0;
}

TEST(Duplicates, PolicyNamesRoundTrip) {
  for (const char* name : {"first", "min", "max", "mean", "error"})
    EXPECT_STREQ(to_string(parse<DuplicatePolicy>(name)), name);
  EXPECT_THROW(parse<DuplicatePolicy>("last"), Error);
}

TEST(Duplicates, EachPolicyChoosesTheHeight) {
  const auto pts = points_with_duplicates();
  struct Case {
    DuplicatePolicy policy;
    double z00, z11;
  };
  for (const Case& c : {Case{DuplicatePolicy::First, 2, 6}, Case{DuplicatePolicy::Min, 1, 5},
                        Case{DuplicatePolicy::Max, 4, 7}, Case{DuplicatePolicy::Mean, 7.0 / 3, 6}}) {
    const TriangulateResult r = triangulate(pts, {.duplicates = c.policy});
    EXPECT_EQ(r.duplicates_merged, 4u) << to_string(c.policy);
    ASSERT_EQ(r.tin.vertices.size(), 5u);
    EXPECT_DOUBLE_EQ(z_at(r.tin, 0, 0), c.z00) << to_string(c.policy);
    EXPECT_DOUBLE_EQ(z_at(r.tin, 1, 1), c.z11) << to_string(c.policy);
    EXPECT_TRUE(validate(r.tin).ok);
  }
}

TEST(Duplicates, KeepsInputOrderAndMapsEveryInputPoint) {
  const auto pts = points_with_duplicates();
  const TriangulateResult r = triangulate(pts, {.duplicates = DuplicatePolicy::First});
  // Distinct points in order of first occurrence: inputs 0, 1, 2, 4, 7.
  const std::vector<std::size_t> firsts = {0, 1, 2, 4, 7};
  for (std::size_t k = 0; k < firsts.size(); ++k) EXPECT_EQ(r.tin.vertices[k], pts[firsts[k]]);
  ASSERT_EQ(r.vertex_of_input.size(), pts.size());  // filled because points were merged
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(r.tin.vertices[r.vertex_of_input[i]].x, pts[i].x);
    EXPECT_EQ(r.tin.vertices[r.vertex_of_input[i]].y, pts[i].y);
  }
}

TEST(Duplicates, ErrorPolicyNamesThePair) {
  try {
    triangulate(points_with_duplicates(), {.duplicates = DuplicatePolicy::Error});
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("points 1 and 4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("4 duplicates"), std::string::npos) << msg;
  }
}

TEST(Duplicates, MeanKeepsDigitsAtUtmScale) {
  std::vector<Vec3> pts = {{500000, 5400000, 1234.5}, {500010, 5400000, 0}, {500000, 5400010, 0}};
  for (int i = 0; i < 1000; ++i) pts.push_back({500000, 5400000, 1234.5});
  const TriangulateResult r = triangulate(pts);
  EXPECT_EQ(r.duplicates_merged, 1000u);
  EXPECT_EQ(z_at(r.tin, 500000, 5400000), 1234.5);
}

}  // namespace
}  // namespace tinopt
