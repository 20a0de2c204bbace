// The second half of `run` (write the TINs, contour, compare, check, draw, report), shared with `tiles merge`,
// which arrives there with the TINs joined from the tiles instead of computed.
#pragma once
#include <malloc.h>

#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/spill.h"
#include "io/output_dir.h"
#include "optimize/optimize.h"
#include "pipeline/contour_frame.h"
#include "pipeline/run_pipeline.h"

namespace tinopt {

using RunClock = std::chrono::steady_clock;

// The process's peak resident memory so far (getrusage), in bytes.
std::size_t peak_memory_bytes();

// Stage timer: the wall time of each stage goes into the report's "timings", and the peak resident
// memory when it ended into "peak_memory_after" (so the stage that set the peak can be told).
class RunStages {
 public:
  explicit RunStages(const RunHooks& hooks) : hooks_(hooks) {}
  ProgressFn begin(const std::string& name, const std::string& label) {
    name_ = name;
    start_ = RunClock::now();
    return hooks_.progress && !label.empty() ? hooks_.progress(label) : ProgressFn{};
  }
  void end() {
    add(name_, std::chrono::duration<double>(RunClock::now() - start_).count());
    if (hooks_.step_done) hooks_.step_done();
  }
  void add(const std::string& name, double seconds) {
    malloc_trim(0);  // the stage's freed small blocks back to the system, so they do not count in later peaks
    timings_[name] = timings_.value(name, 0.0) + seconds;
    peaks_[name] = peak_memory_bytes();
  }
  nlohmann::json timings(double total) const {
    nlohmann::json t = timings_;
    t["total"] = total;
    return t;
  }
  const nlohmann::json& peaks() const { return peaks_; }

 private:
  const RunHooks& hooks_;
  std::string name_;
  RunClock::time_point start_;
  nlohmann::json timings_ = nlohmann::json::object();
  nlohmann::json peaks_ = nlohmann::json::object();
};

// Height curves of both TINs at the same levels, which the Delaunay TIN's height range decides.
struct RunCurves {
  ContourLevels spec;  // with the interval chosen when none was given
  std::vector<double> levels;
  FrameCurves delaunay, optimized;
};

// `text` into the file at `path` (a staged output); throws Error naming it when the write fails.
void write_text(const std::string& path, const std::string& text);

// One input file in report.json's input.files[] (docs/report.md); tiles plan keeps them in its manifest.
nlohmann::json input_file_json(const InputFileReport& file);
// What each constraint file gave, in report.json's constraints section; tiles plan keeps them too.
nlohmann::json constraint_files_json(const std::vector<ConstraintFileReport>& files);
std::vector<ConstraintFileReport> constraint_files_from_json(const nlohmann::json& files);

// Writes every output of `run` into `out` and commits it. `pair`: points.triangulation.tin and the optimised
// TIN, both in points.frame; with a lean pair it holds one TIN at a time. `curves`: the height curves when
// the caller has them (null: contoured here). `extra`: keys added to report.json.
RunResult finish_run(const RunOptions& o, PointsTin& points, TinPair& pair, const OptimizeReport& report,
                     const std::string& target_crs, OutputDir& out, RunStages& stages, RunClock::time_point t0,
                     const RunCurves* curves = nullptr, const nlohmann::json& extra = {});

}  // namespace tinopt
