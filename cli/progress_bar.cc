#include "cli/progress_bar.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "study/model_keys.h"
#include "study/units.h"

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

OptimizationProgress::OptimizationProgress(std::vector<std::string> variables, double interval_s)
    : variables_(std::move(variables)), interval_s_(interval_s) {}

std::string OptimizationProgress::Add(const Design& design, double elapsed_s) {
  ++designs_;
  if (design.replayed) ++replayed_;
  if (!design.ok) ++failed_;
  // the best feasible design: the smallest objective (the optimizer's own choice of the optimum, feasible first)
  if (design.feasible && std::isfinite(design.objective) && (!has_best_ || design.objective < best_.objective)) {
    best_ = design;
    has_best_ = true;
  }
  latest_ = design;
  pending_ = true;
  if (designs_ > 1 && elapsed_s - last_line_s_ < interval_s_) return std::string();
  return Line(elapsed_s);
}

std::string OptimizationProgress::Finish(double elapsed_s) { return pending_ ? Line(elapsed_s) : std::string(); }

std::string OptimizationProgress::Line(double elapsed_s) {
  pending_ = false;
  last_line_s_ = elapsed_s;
  std::string line = fmt::format("tdb: {} design{}", designs_, designs_ == 1 ? "" : "s");
  if (replayed_ > 0) line += fmt::format(" ({} replayed)", replayed_);
  if (failed_ > 0) line += fmt::format(" ({} failed)", failed_);
  line += "  " + ProgressBar::Duration(elapsed_s);
  if (!has_best_) {
    line += "  no feasible design yet";
  } else if (best_.index != best_printed_) {
    line += fmt::format("  best J={:.4g} at #{} ({})", best_.objective, best_.index, DesignText(variables_, best_.x_si));
    best_printed_ = best_.index;
  } else {
    line += fmt::format("  best J={:.4g} at #{} (as before)", best_.objective, best_.index);
  }
  if (!latest_.ok) {
    // the first words of why: the whole message is in evaluations.csv
    constexpr std::size_t kMessageLength = 60;
    std::string why = latest_.message;
    if (why.size() > kMessageLength) {
      const std::size_t cut = why.rfind(' ', kMessageLength);  // at a word
      why = why.substr(0, cut == std::string::npos || cut == 0 ? kMessageLength : cut) + "...";
    }
    line += fmt::format("  latest #{} failed: {}", latest_.index, why);
  } else {
    line += fmt::format("  latest #{} {}", latest_.index, latest_.feasible ? "feasible" : "infeasible");
  }
  return line + "\n";
}

std::string OptimizationProgress::DesignText(const std::vector<std::string>& keys, const std::vector<double>& x_si) {
  auto last_part = [](const std::string& key) { return key.substr(key.rfind('.') + 1); };
  std::string text;
  for (std::size_t i = 0; i < keys.size() && i < x_si.size(); ++i) {
    std::string label = last_part(keys[i]);
    for (std::size_t j = 0; j < keys.size(); ++j)
      if (j != i && last_part(keys[j]) == label) label = keys[i];  // "rotor.x" and "ring.x": the whole keys
    const study::KeySpec* spec = study::FindKey(keys[i]);
    std::string value = fmt::format("{:.4g}", x_si[i]);
    if (spec) {
      if (const study::Unit* unit = study::EngineeringUnitFor(spec->dimension, x_si[i]))
        value = fmt::format("{:.4g} {}", (x_si[i] - unit->offset) / unit->scale, unit->name);
      else if (!spec->SiUnit().empty())
        value += " " + std::string(spec->SiUnit());
    }
    text += (i ? ", " : "") + label + " " + value;
  }
  return text;
}

std::string CalibrationProgress::Add(const Iteration& iteration, double elapsed_s) {
  ++count_;
  // a rejected step's cost is that of a candidate the solver did not take: not a point of the fit
  if (iteration.step_successful && (!has_best_ || iteration.cost < best_.cost)) {
    best_ = iteration;
    has_best_ = true;
  }
  latest_ = iteration;
  pending_ = true;
  if (count_ > 1 && elapsed_s - last_line_s_ < interval_s_) return std::string();
  return Line(elapsed_s);
}

std::string CalibrationProgress::Finish(double elapsed_s) { return pending_ ? Line(elapsed_s) : std::string(); }

std::string CalibrationProgress::Line(double elapsed_s) {
  pending_ = false;
  last_line_s_ = elapsed_s;
  std::string line = fmt::format("tdb: fit iteration {}  {}  cost {:.4g}", latest_.iteration,
                                 ProgressBar::Duration(elapsed_s), latest_.cost);
  if (latest_.iteration > 0)
    line += fmt::format("  step {:.3g} {}", latest_.step_norm, latest_.step_successful ? "accepted" : "rejected");
  if (has_best_) line += fmt::format("  best {:.4g} at #{}", best_.cost, best_.iteration);
  return line + fmt::format("  {} simulations\n", latest_.simulations);
}

}  // namespace tdb::cli
