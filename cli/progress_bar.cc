#include "cli/progress_bar.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace tdb::cli {
namespace {

constexpr int kBarWidth = 20;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ProgressBar::ProgressBar(std::FILE* stream, bool enabled, double delay_s, double redraw_s)
    : stream_(stream),
      enabled_(enabled && stream != nullptr),
      delay_s_(delay_s),
      redraw_s_(redraw_s),
      created_(std::chrono::steady_clock::now()),
      phase_start_(created_) {
  // a ticker redraws while nothing finishes (a long case), so that the time keeps moving
  if (enabled_) ticker_ = std::thread([this] { Tick(); });
}

ProgressBar::~ProgressBar() {
  Finish();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void ProgressBar::Start(const std::string& label, const std::string& unit, int total, int already) {
  std::lock_guard<std::mutex> lock(mutex_);
  label_ = label;
  unit_ = unit;
  total_ = total;
  done_ = already;
  computed_ = 0;
  active_ = true;
  phase_start_ = std::chrono::steady_clock::now();
  DrawLocked(false);
}

void ProgressBar::Advance(bool reused) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (!reused) ++computed_;
  total_ = std::max(total_, done_);
  DrawLocked(false);
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!active_) return;
  DrawLocked(true);
  if (drawn_) std::fputc('\n', stream_), std::fflush(stream_);
  active_ = false;
  drawn_ = false;
  drawn_length_ = 0;
}

void ProgressBar::Tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::duration<double>(redraw_s_));
    if (!stop_) DrawLocked(false);
  }
}

void ProgressBar::DrawLocked(bool final) {
  if (!enabled_ || !active_ || SecondsSince(created_) < delay_s_) return;
  const double elapsed = SecondsSince(phase_start_);
  std::string line = final ? fmt::format("{}: {} {} in {}", label_, done_, unit_, Duration(elapsed))
                           : Line(label_, unit_, done_, total_, computed_, elapsed);
  // blanks over what is left of a longer previous line
  const std::size_t length = line.size();
  if (length < drawn_length_) line.append(drawn_length_ - length, ' ');
  std::fputc('\r', stream_);
  std::fputs(line.c_str(), stream_);
  std::fflush(stream_);
  drawn_ = true;
  drawn_length_ = length;
}

std::string ProgressBar::Line(const std::string& label, const std::string& unit, int done, int total,
                              int computed, double elapsed_s) {
  const double fraction = total > 0 ? std::clamp(static_cast<double>(done) / total, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(fraction * kBarWidth));
  std::string line = fmt::format("{} [{}{}] {}/{} {}", label, std::string(static_cast<std::size_t>(filled), '#'),
                                 std::string(static_cast<std::size_t>(kBarWidth - filled), '.'), done, total, unit);
  // the rate of what this run computed; the time left from it
  if (computed > 0 && elapsed_s > 0) {
    const double rate = computed / elapsed_s;
    line += fmt::format("  {:.2g} {}/s", rate, unit);
    if (done < total) line += fmt::format("  {} left", Duration((total - done) / rate));
  } else {
    line += fmt::format("  {} elapsed", Duration(elapsed_s));
  }
  return line;
}

std::string ProgressBar::Duration(double seconds) {
  if (!(seconds >= 0)) return "?";
  if (seconds < 10) return fmt::format("{:.1f} s", seconds);
  const long whole = std::lround(seconds);
  if (whole < 60) return fmt::format("{} s", whole);
  if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02} min", whole / 3600, (whole % 3600) / 60);
}

}  // namespace tdb::cli
