// The one fork-join shape of the library: two halves of a job, on two threads. Every place that runs work on a
// second thread goes through in_halves(), so an exception on either thread reaches the caller.
#pragma once
#include <cstddef>
#include <exception>
#include <thread>

namespace tinopt {

// How many items a linear pass must hold (triangles, edges, points or contour crossings: one unit of the
// loop) before it is cut in two halves on two threads. Starting and joining a thread costs tens of
// microseconds. The cheapest items (a triangle normal, an edge length and energy) cost some nanoseconds,
// so at 100 k items a half is a few hundred microseconds of work and the thread pays for itself; below
// it such a pass takes about a millisecond or less. Costlier items (a point projection about a
// microsecond, a contour crossing a fraction of one) would gain from two threads earlier too, but by
// some tens of milliseconds at most; one value keeps the rule simple. Those two passes used 200 k
// before; measured on this machine (2 vCPU shared, load about 13; best of 7-15 runs), two threads pay
// there from 100 k: 100 k points projected in 176 ms against 284 ms on one thread, 134 k crossings
// contoured in 82 ms against 115 ms.
// The optimiser's choice of two regions (kParallelEdges, optimize/regions.h) is not a cost threshold:
// it changes the algorithm, and with it the result.
inline constexpr std::size_t kTwoThreadItems = 100'000;

// Whether a pass over `items` items is cut in two (see kTwoThreadItems).
inline bool worth_two_threads(std::size_t items) { return items >= kTwoThreadItems; }

// Half `k` (0 or 1) of [0, n) when `split`, else all of it: [begin, end).
struct HalfRange {
  std::size_t begin, end;
};
inline HalfRange half_of(std::size_t n, int k, bool split) {
  if (!split) return {0, n};
  return {static_cast<std::size_t>(k) * n / 2, (static_cast<std::size_t>(k) + 1) * n / 2};
}

// Runs work(0) on this thread and work(1) on a second one, or work(0) alone when `split` is false. Both
// always finish before it returns; then an exception from either is rethrown here (work(0)'s when both
// threw), so a throw on the second thread never reaches std::terminate.
template <class W>
void in_halves(bool split, W&& work) {
  if (!split) return work(0);
  std::exception_ptr failure[2];
  std::thread other([&] {
    try {
      work(1);
    } catch (...) {
      failure[1] = std::current_exception();
    }
  });
  try {
    work(0);
  } catch (...) {
    failure[0] = std::current_exception();
  }
  other.join();
  for (const std::exception_ptr& f : failure)
    if (f) std::rethrow_exception(f);
}

// Runs work(begin, end) over [0, n): two halves on two threads when worth_two_threads(n) and `threads` >= 2.
template <class W>
void for_halves(std::size_t n, W&& work, int threads = 2) {
  const bool split = threads >= 2 && worth_two_threads(n);
  in_halves(split, [&](int k) {
    const HalfRange r = half_of(n, k, split);
    work(r.begin, r.end);
  });
}

}  // namespace tinopt
