#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace furrow {
std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  char text[32];
  const long s = std::lround(seconds);
  if (s < 60) {
    std::snprintf(text, sizeof(text), "%ld s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof(text), "%ld min %02ld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  }
  return text;
}

ProgressOptions::Mode ResolveProgressMode(std::FILE* out, ProgressOptions::Mode mode) {
  if (!out) return ProgressOptions::Mode::kSilent;
  if (mode != ProgressOptions::Mode::kAuto) return mode;
  return ::isatty(::fileno(out)) ? ProgressOptions::Mode::kTerminal : ProgressOptions::Mode::kPlain;
}

double ProgressSeconds(const std::function<double()>& clock) {
  if (clock) return clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void EndProgressLine(std::FILE* out, bool line_open) {
  if (!line_open) return;
  std::fputc('\n', out);
  std::fflush(out);
}

ProgressReporter::ProgressReporter(std::FILE* out, ProgressOptions options)
    : out_(out), options_(std::move(options)), mode_(ResolveProgressMode(out_, options_.mode)) {}

ProgressReporter::~ProgressReporter() { EndProgressLine(out_, line_open_); }

double ProgressReporter::Now() const { return ProgressSeconds(options_.clock); }

std::string ProgressReporter::PlainLine(const std::string& phase, double fraction, double sim_time,
                                        double elapsed, double eta) {
  char text[256];
  std::snprintf(text, sizeof(text), "%s %3.0f%% t=%.6f s  elapsed %s  ETA %s", phase.c_str(),
                100.0 * std::clamp(fraction, 0.0, 1.0), sim_time, FormatDuration(elapsed).c_str(),
                FormatDuration(eta).c_str());
  return text;
}

void ProgressReporter::BeginPhase(const std::string& name, int64_t total_steps) {
  if (line_open_) {
    std::fputc('\n', out_);
    line_open_ = false;
  }
  phase_ = name;
  total_ = std::max<int64_t>(total_steps, 1);
  if (mode_ == ProgressOptions::Mode::kSilent) {
    next_check_ = INT64_MAX;
    return;
  }
  phase_start_ = last_check_time_ = last_print_time_ = Now();
  last_check_step_ = 0;
  // The first checks come early: a slow phase (seconds per step) must still report.
  check_interval_ = 1;
  next_check_ = check_interval_;
  next_plain_fraction_ = options_.plain_fraction;
}

void ProgressReporter::Check(int64_t step, double sim_time) {
  const double now = Now();
  // Aim the next clock read about redraw_seconds ahead at the rate seen so far.
  const double dt = now - last_check_time_;
  const int64_t steps = step - last_check_step_;
  if (dt > 0.0 && steps > 0) {
    const double rate = steps / dt;
    check_interval_ = std::clamp<int64_t>(static_cast<int64_t>(rate * options_.redraw_seconds), 1,
                                          int64_t{1} << 20);
  } else {
    check_interval_ = std::min<int64_t>(check_interval_ * 2, int64_t{1} << 20);
  }
  last_check_time_ = now;
  last_check_step_ = step;
  next_check_ = step + check_interval_;

  const double fraction = static_cast<double>(step) / static_cast<double>(total_);
  if (mode_ == ProgressOptions::Mode::kTerminal) {
    Print(step, sim_time, now, false);
  } else if (fraction >= next_plain_fraction_ || now - last_print_time_ >= options_.plain_seconds) {
    Print(step, sim_time, now, false);
    while (next_plain_fraction_ <= fraction) next_plain_fraction_ += options_.plain_fraction;
  }
}

void ProgressReporter::Print(int64_t step, double sim_time, double now, bool final_line) {
  const double fraction =
      std::clamp(static_cast<double>(step) / static_cast<double>(total_), 0.0, 1.0);
  const double elapsed = now - phase_start_;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : NAN;
  last_print_time_ = now;
  if (mode_ == ProgressOptions::Mode::kTerminal) {
    const int filled = static_cast<int>(fraction * options_.bar_width);
    std::string bar(filled, '#');
    bar.append(options_.bar_width - filled, '-');
    // \r returns to the start, \033[K clears what a longer previous line left.
    std::fprintf(out_, "\r[%s] %s\033[K", bar.c_str(),
                 PlainLine(phase_, fraction, sim_time, elapsed, final_line ? 0.0 : eta).c_str());
    line_open_ = true;
    if (final_line) {
      std::fputc('\n', out_);
      line_open_ = false;
    }
  } else {
    std::fprintf(out_, "%s\n",
                 PlainLine(phase_, fraction, sim_time, elapsed, final_line ? 0.0 : eta).c_str());
  }
  std::fflush(out_);
}

void ProgressReporter::EndPhase(int64_t step, double sim_time) {
  if (mode_ == ProgressOptions::Mode::kSilent || phase_.empty()) return;
  Print(step, sim_time, Now(), true);
  next_check_ = INT64_MAX;
  phase_.clear();
}

}  // namespace furrow
