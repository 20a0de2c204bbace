// Every enum with names: parse(to_string(v)) == v for every value, and each name once.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/duplicates.h"
#include "core/energy.h"
#include "core/enum_table.h"
#include "io/las_reader.h"
#include "optimize/optimize.h"
#include "optimize/swap.h"
#include "render/render.h"

namespace tinopt {
namespace {

template <class E>
void expect_round_trip() {
  const auto& table = names_of(E{});
  std::set<std::string> seen;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const E v = static_cast<E>(i);
    EXPECT_EQ(parse<E>(to_string(v)), v) << table.what << " " << i;
    EXPECT_TRUE(seen.insert(to_string(v)).second) << table.what << ": '" << to_string(v) << "' twice";
  }
  EXPECT_THROW(parse<E>("no such name"), Error) << table.what;
}

TEST(EnumTable, EveryNameRoundTrips) {
  expect_round_trip<DuplicatePolicy>();
  expect_round_trip<EnergyKind>();
  expect_round_trip<Strategy>();
  expect_round_trip<Schedule>();
  expect_round_trip<Rejection>();
  expect_round_trip<LasReturns>();
  expect_round_trip<ImageFormat>();
}

TEST(EnumTable, UnknownNameListsTheChoices) {
  try {
    parse<Schedule>("fast");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown schedule 'fast' (use paper or adaptive)");
  }
  EXPECT_EQ(kStrategies.list(" | ", " | "), "anneal | greedy | none | randomize");
  EXPECT_EQ(join({"a"}), "a");
  EXPECT_EQ(join({}), "");
}

TEST(EnumTable, RejectionCountersCoverEveryKind) {
  EXPECT_EQ(kRejectionKinds, static_cast<int>(kRejections.size()));
  EXPECT_STREQ(to_string(Rejection::Dihedral), "dihedral");
  EXPECT_EQ(static_cast<int>(Rejection::Dihedral), kRejectionKinds - 1);
}

}  // namespace
}  // namespace tinopt
