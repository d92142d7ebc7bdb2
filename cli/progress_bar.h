// A one-line progress bar on a terminal: what is done of the total, the rate and the time left, redrawn in
// place with '\r'. It shows only once the run has taken more than a second, and never when the stream is not a
// terminal or the run is --quiet (the caller decides: `enabled`). No library: Debian 12 packages none for C++.
#ifndef TDB_CLI_PROGRESS_BAR_H_
#define TDB_CLI_PROGRESS_BAR_H_

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "study/sweep.h"

namespace tdb::cli {

// Also the observer of a sweep's stages (study/sweep.h).
class ProgressBar : public study::SweepObserver {
 public:
  // `stream` is written from a ticker thread (every `redraw_s`) and from Advance; nothing is written when
  // `enabled` is false, nor before `delay_s` have passed since construction.
  ProgressBar(std::FILE* stream, bool enabled, double delay_s = 1.0, double redraw_s = 0.2);
  ~ProgressBar() override;  // Finish()
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // A new phase, e.g. ("sweep", "cases", 15, 3): `already` of `total` were done before (reused), so the rate
  // and the time left count only what this run does.
  void Start(const std::string& label, const std::string& unit, int total, int already = 0);
  // One more done (thread-safe); `reused` ones do not count towards the rate.
  void Advance(bool reused = false);
  // Ends the line when it was drawn, so that what is printed next starts on a fresh line.
  void Finish();

  bool enabled() const { return enabled_; }

  void OnStageStart(std::string_view stage, std::string_view unit, int total, int already_done) override {
    Start(std::string(stage), std::string(unit), total, already_done);
  }
  void OnDropFinished(bool reused) override { Advance(reused); }
  void OnStageEnd() override { Finish(); }

  // The line for these numbers, e.g. "sweep [#######.............] 7/15 cases  1.9 cases/s  4 s left".
  static std::string Line(const std::string& label, const std::string& unit, int done, int total, int computed,
                          double elapsed_s);
  // "0.4 s", "12 s", "3 min 05 s", "1 h 02 min"
  static std::string Duration(double seconds);

 private:
  void Tick();
  void DrawLocked(bool final);

  std::FILE* stream_;
  const bool enabled_;
  const double delay_s_;
  const double redraw_s_;
  const std::chrono::steady_clock::time_point created_;

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool active_ = false;  // a phase was started and not finished
  bool drawn_ = false;   // the current line is on the terminal
  std::size_t drawn_length_ = 0;
  std::string label_, unit_;
  int total_ = 0, done_ = 0, computed_ = 0;
  std::chrono::steady_clock::time_point phase_start_;
  std::thread ticker_;
};

// The console of an optimization (cli/optimize_run.cc): a short line now and then instead of one per design —
// how many designs, the best feasible objective so far with its design in engineering units, and how the
// latest went, e.g.
//   tdb: 12 designs  1.3 s  best J=0.05076 at #10 (radial_clearance 0.1815 mm, friction 0.05)  latest #12 infeasible
// A line is due at the first design, then once `interval_s` has passed since the last one (a batch of
// evaluations, e.g. Ipopt's finite differences or a replay, arrives within an interval and gives one line;
// an optimizer whose designs take longer than the interval gets a line per iteration), and at the end. The best
// design is spelled out only when it changed since the line before. Pure text: the caller prints it.
class OptimizationProgress {
 public:
  struct Design {
    int index = 0;           // 0: the baseline
    bool replayed = false;   // from evaluations.csv, not simulated
    bool ok = false;         // every scenario simulated, the metrics finite
    bool feasible = false;   // ok and every constraint met
    double objective = std::numeric_limits<double>::quiet_NaN();  // [1]
    std::vector<double> x_si;  // [SI] per variable
    std::string message;       // why not ok
  };

  // `variables`: the design variables' keys, in the order of Design::x_si (their units from the key table)
  explicit OptimizationProgress(std::vector<std::string> variables, double interval_s = 1.0);

  // The line to print for one more design, `elapsed_s` after the start, or "" when none is due.
  std::string Add(const Design& design, double elapsed_s);
  // The last line, when designs came since the last line; "" otherwise.
  std::string Finish(double elapsed_s);

  // "radial_clearance 0.1815 mm, radial_stiffness 1e+08 N/m, friction 0.05": each variable by the last part
  // of its key (the whole key when two share it), in the engineering unit of its dimension (mm, kN, r/min,
  // degC, MPa), else in SI, with 4 significant digits.
  static std::string DesignText(const std::vector<std::string>& keys, const std::vector<double>& x_si);

 private:
  std::string Line(double elapsed_s);

  std::vector<std::string> variables_;
  double interval_s_;
  int designs_ = 0, replayed_ = 0, failed_ = 0;
  bool has_best_ = false;
  Design best_, latest_;
  int best_printed_ = -1;  // the index of the best design the last line spelled out
  bool pending_ = false;   // designs came since the last line
  double last_line_s_ = 0;
};

// The console of a calibration (cli/calibrate_run.cc), in the style of OptimizationProgress: after a Ceres
// iteration a line when `interval_s` has passed since the last one (and at the first), e.g.
//   tdb: fit iteration 4  12.3 s  cost 5.12e+04  step 0.083 accepted  best 5.12e+04 at #4  39 simulations
// cost: 1/2 sum rho(r^2) of the step tried; step: its norm in fitted coordinates; best: the lowest cost of an
// accepted step (or the initial point). Pure text: the caller prints it.
class CalibrationProgress {
 public:
  struct Iteration {
    int iteration = 0;  // 0: the initial point
    double cost = 0;
    double step_norm = 0;
    bool step_successful = true;
    long simulations = 0;
  };
  explicit CalibrationProgress(double interval_s = 1.0) : interval_s_(interval_s) {}

  // The line to print for one more iteration, `elapsed_s` after the start, or "" when none is due.
  std::string Add(const Iteration& iteration, double elapsed_s);
  // The last line, when iterations came since the last line; "" otherwise.
  std::string Finish(double elapsed_s);

 private:
  std::string Line(double elapsed_s);

  double interval_s_;
  int count_ = 0;
  bool has_best_ = false;
  Iteration best_, latest_;
  bool pending_ = false;
  double last_line_s_ = 0;
};

}  // namespace tdb::cli

#endif  // TDB_CLI_PROGRESS_BAR_H_
