#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/exact_sum.h"

namespace tinopt {
namespace {

double exact(const std::vector<double>& xs) {
  ExactSum s;
  for (double x : xs) s.add(x);
  return s.value();
}

TEST(ExactSum, EmptyIsZero) { EXPECT_EQ(ExactSum{}.value(), 0.0); }

TEST(ExactSum, KeepsWhatAPlainSumLoses) {
  EXPECT_EQ(exact({1e16, 1.0, -1e16}), 1.0);  // a plain sum gives 0
  EXPECT_EQ(exact({1.0, 1e-30, -1.0}), 1e-30);
  // Ten times the double nearest 0.1 is 1 + 5.55e-17, which rounds to 1 (a plain sum: 0.9999999999999999).
  EXPECT_EQ(exact(std::vector<double>(10, 0.1)), 1.0);
  EXPECT_EQ(exact({0.5, 0.25, -0.75}), 0.0);
  EXPECT_EQ(exact({-3.5, 1.25}), -2.25);
}

TEST(ExactSum, RoundsToNearestAndTiesToEven) {
  const double ulp = std::ldexp(1.0, -52);  // of 1
  EXPECT_EQ(exact({1.0, ulp / 2}), 1.0);                          // a tie: even
  EXPECT_EQ(exact({1.0 + ulp, ulp / 2}), 1.0 + 2 * ulp);           // a tie: even, upwards
  EXPECT_EQ(exact({1.0, ulp / 2, 1e-300}), 1.0 + ulp);             // just above the tie
  EXPECT_EQ(exact({1.0, ulp / 2, -1e-300}), 1.0);                  // just below it
  EXPECT_EQ(exact({-1.0, -ulp / 2, -1e-300}), -(1.0 + ulp));       // the same, negative
}

TEST(ExactSum, CoversTheWholeRange) {
  const double big = std::numeric_limits<double>::max(), tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(exact({big, -big, tiny}), tiny);
  EXPECT_EQ(exact({big, tiny, -tiny}), big);
  EXPECT_EQ(exact({big / 2, big / 4}), big / 2 + big / 4);
  EXPECT_EQ(exact({big, big}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact({-big, -big}), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact({tiny, tiny, tiny}), 3 * tiny);
  EXPECT_EQ(exact({1.0, std::numeric_limits<double>::infinity()}), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(exact({1.0, std::numeric_limits<double>::quiet_NaN()})));
}

TEST(ExactSum, DoesNotDependOnTheOrderNorOnHowItIsSplit) {
  // Energies of a TIN: many small terms over 20 orders of magnitude, where a plain sum's last bits move
  // with the order.
  std::mt19937_64 rng(7);
  std::vector<double> xs(200000);
  for (double& x : xs) x = std::ldexp(std::generate_canonical<double, 64>(rng), static_cast<int>(rng() % 70) - 60);
  const double want = exact(xs);
  double plain = 0;
  for (double x : xs) plain += x;
  EXPECT_NEAR(want, plain, 1e-12 * want);
  bool plain_moved = false;
  for (int round = 0; round < 3; ++round) {
    std::shuffle(xs.begin(), xs.end(), rng);
    EXPECT_EQ(exact(xs), want);
    double p = 0;
    for (double x : xs) p += x;
    plain_moved = plain_moved || p != plain;
    ExactSum a, b;  // two halves, merged
    for (std::size_t i = 0; i < xs.size(); ++i) (i < xs.size() / 3 ? a : b).add(xs[i]);
    a.add(b);
    EXPECT_EQ(a.value(), want);
  }
  EXPECT_TRUE(plain_moved) << "the test would not tell an exact sum from a plain one";
}

}  // namespace
}  // namespace tinopt
