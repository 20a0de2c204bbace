#include "core/progress.h"

#include <unistd.h>

#include <algorithm>

namespace tinopt {

TerminalProgress::TerminalProgress(std::string label, bool quiet)
    : label_(std::move(label)), active_(!quiet && isatty(STDERR_FILENO)) {}

TerminalProgress::~TerminalProgress() {
  if (started_ && !finished_) std::fputc('\n', stderr);
}

void TerminalProgress::operator()(double fraction) {
  if (!active_ || finished_) return;
  if (!started_) {
    std::fprintf(stderr, "%s ", label_.c_str());
    started_ = true;
  }
  // 40 steps of 2.5 %: every 4th step is a number (0, 10, ..., 100), the others a dot.
  const int step = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 40.0 + 1e-9);
  while (printed_ < step) {
    ++printed_;
    if (printed_ % 4 == 0)
      std::fprintf(stderr, "%d", printed_ / 4 * 10);
    else
      std::fputc('.', stderr);
  }
  if (step >= 40) {
    std::fputs(" - done.\n", stderr);
    finished_ = true;
  }
  std::fflush(stderr);
}

void TerminalProgress::finish() { (*this)(1.0); }

}  // namespace tinopt
