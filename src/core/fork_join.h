// The one fork-join shape the linear passes use: two halves of a job, on two threads.
#pragma once
#include <exception>
#include <thread>

namespace tinopt {

// Runs work(0) and work(1) on two threads, or work(0) alone when `split` is false. An exception from the
// second thread is rethrown here.
template <class W>
void in_halves(bool split, W&& work) {
  if (!split) return work(0);
  std::exception_ptr failure;
  std::thread other([&] {
    try {
      work(1);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  work(0);
  other.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace tinopt
