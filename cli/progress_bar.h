// A one-line progress bar on a terminal: what is done of the total, the rate and the time left, redrawn in
// place with '\r'. It shows only once the run has taken more than a second, and never when the stream is not a
// terminal or the run is --quiet (the caller decides: `enabled`). No library: Debian 12 packages none for C++.
#ifndef TDB_CLI_PROGRESS_BAR_H_
#define TDB_CLI_PROGRESS_BAR_H_

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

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

}  // namespace tdb::cli

#endif  // TDB_CLI_PROGRESS_BAR_H_
