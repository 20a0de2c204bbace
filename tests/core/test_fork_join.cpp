// The fork-join helper: both halves run, on two threads, and an exception from either reaches the caller.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/fork_join.h"

namespace tinopt {
namespace {

struct Outcome {
  std::string caught;  // what the caller caught, "" for nothing
  int finished = 0;    // halves that ran to their end
};

// Runs in_halves with the halves in `throwing` throwing (after the other half has started, so both
// threads are really in flight) and reports what the caller saw.
Outcome run(bool split, std::vector<int> throwing) {
  Outcome out;
  std::atomic<int> started{0}, finished{0};
  try {
    in_halves(split, [&](int k) {
      ++started;
      if (split)
        while (started.load() < 2) std::this_thread::yield();
      for (int t : throwing)
        if (t == k) throw std::runtime_error("half " + std::to_string(k));
      ++finished;
    });
  } catch (const std::runtime_error& e) {
    out.caught = e.what();
  }
  out.finished = finished.load();
  return out;
}

TEST(ForkJoin, NoThrowRunsBothHalves) {
  const Outcome o = run(true, {});
  EXPECT_EQ(o.caught, "");
  EXPECT_EQ(o.finished, 2);
}

TEST(ForkJoin, ThrowOnTheSecondThreadReachesTheCaller) {
  const Outcome o = run(true, {1});
  EXPECT_EQ(o.caught, "half 1");
  EXPECT_EQ(o.finished, 1);  // the other half still ran to its end
}

TEST(ForkJoin, ThrowOnTheCallingThreadWaitsForTheOther) {
  const Outcome o = run(true, {0});
  EXPECT_EQ(o.caught, "half 0");
  EXPECT_EQ(o.finished, 1);
}

TEST(ForkJoin, BothThrowingGivesTheFirstHalfs) {
  const Outcome o = run(true, {0, 1});
  EXPECT_EQ(o.caught, "half 0");
  EXPECT_EQ(o.finished, 0);
}

TEST(ForkJoin, UnsplitRunsHalfZeroAloneOnThisThread) {
  const std::thread::id me = std::this_thread::get_id();
  std::vector<int> ran;
  in_halves(false, [&](int k) {
    EXPECT_EQ(std::this_thread::get_id(), me);
    ran.push_back(k);
  });
  EXPECT_EQ(ran, std::vector<int>{0});
  EXPECT_EQ(run(false, {0}).caught, "half 0");
}

TEST(ForkJoin, SplitRunsTheSecondHalfOnAnotherThread) {
  const std::thread::id me = std::this_thread::get_id();
  std::thread::id where[2];
  in_halves(true, [&](int k) { where[k] = std::this_thread::get_id(); });
  EXPECT_EQ(where[0], me);
  EXPECT_NE(where[1], me);
}

TEST(ForkJoin, ForHalvesCoversTheRangeOnceAndSplitsAtTheThreshold) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{7}, kTwoThreadItems - 1, kTwoThreadItems, kTwoThreadItems + 1}) {
    std::vector<int> hits(n, 0);
    std::atomic<int> calls{0};
    for_halves(n, [&](std::size_t lo, std::size_t hi) {
      ++calls;
      for (std::size_t i = lo; i < hi; ++i) ++hits[i];
    });
    EXPECT_EQ(calls.load(), worth_two_threads(n) ? 2 : 1) << n;
    EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), static_cast<std::ptrdiff_t>(n)) << n;
  }
  std::atomic<int> calls{0};
  for_halves(kTwoThreadItems, [&](std::size_t, std::size_t) { ++calls; }, 1);  // one thread asked for
  EXPECT_EQ(calls.load(), 1);
}

TEST(ForkJoin, ForHalvesRethrowsFromTheSecondHalf) {
  EXPECT_THROW(for_halves(kTwoThreadItems,
                          [&](std::size_t lo, std::size_t) {
                            if (lo > 0) throw std::runtime_error("upper half");
                          }),
               std::runtime_error);
}

}  // namespace
}  // namespace tinopt
