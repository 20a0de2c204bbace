// Progress reporting: long algorithms take a ProgressFn (fraction done in [0,1]) and know nothing of terminals.
#pragma once
#include <cstdio>
#include <functional>
#include <string>

namespace tinopt {

using ProgressFn = std::function<void(double fraction)>;

// GDAL-style "0...10...20...30...40...50...60...70...80...90...100 - done." on stderr.
// Silent when quiet or when stderr is not a terminal, so logs and CI stay clean.
class TerminalProgress {
 public:
  explicit TerminalProgress(std::string label, bool quiet = false);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  void operator()(double fraction);
  void finish();
  ProgressFn fn() { return [this](double f) { (*this)(f); }; }
  bool active() const { return active_; }

 private:
  std::string label_;
  bool active_ = false;
  bool started_ = false;
  bool finished_ = false;
  int printed_ = -1;  // last 2.5 % step printed
};

}  // namespace tinopt
