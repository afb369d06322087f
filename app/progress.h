// Progress of a run on stderr. On a terminal: one line redrawn in place (bar, percent, simulated
// time, phase, ETA). Otherwise (a log file, a batch job): a plain line every ~10 % or ~10 s.
// Update() is meant to be called every step: it compares the step with a precomputed threshold
// and reads the clock only every few thousand steps (about 10 times a second).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace furrow {

struct ProgressOptions {
  // Terminal mode; by default isatty(fileno(out)).
  enum class Mode { kAuto, kTerminal, kPlain, kSilent } mode = Mode::kAuto;
  double redraw_seconds = 0.1;    // terminal: redraw at most this often
  double plain_fraction = 0.1;    // plain: a line every this fraction of the phase ...
  double plain_seconds = 10.0;    // ... or every this many seconds of wall time
  int bar_width = 30;             // terminal: characters of the bar
  std::function<double()> clock;  // wall seconds; default steady_clock (tests inject one)
};

// "42 s", "3 min 05 s", "2 h 07 min"; "?" for a negative or unknown time.
std::string FormatDuration(double seconds);

// What every progress display shares (this one and the study's, app/study_progress.h):
// kAuto resolved by whether `out` is a terminal, no stream silent ...
ProgressOptions::Mode ResolveProgressMode(std::FILE* out, ProgressOptions::Mode mode);
// ... wall seconds on `clock`, or on the steady clock when it is empty ...
double ProgressSeconds(const std::function<double()>& clock);
// ... and the open terminal line ended when the display goes.
void EndProgressLine(std::FILE* out, bool line_open);

class ProgressReporter {
 public:
  explicit ProgressReporter(std::FILE* out = stderr, ProgressOptions options = {});
  ~ProgressReporter();  // ends the terminal line

  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Starts a phase ("settling", "relaxing", "plowing") of total_steps steps (an upper bound when
  // the phase can end early). Steps passed to Update count from the phase's first step.
  void BeginPhase(const std::string& name, int64_t total_steps);
  // Cheap: returns at once unless step reached the next check.
  void Update(int64_t step, double sim_time) {
    if (step >= next_check_) Check(step, sim_time);
  }
  // Ends the phase with a final line (100 % if completed, else where it stopped).
  void EndPhase(int64_t step, double sim_time);

  bool terminal() const { return mode_ == ProgressOptions::Mode::kTerminal; }

  // The plain-mode line for a state, exposed for tests:
  // "plowing  40% t=0.400000 s  elapsed 12 s  ETA 18 s".
  static std::string PlainLine(const std::string& phase, double fraction, double sim_time,
                               double elapsed, double eta);

 private:
  void Check(int64_t step, double sim_time);
  void Print(int64_t step, double sim_time, double now, bool final_line);
  double Now() const;

  std::FILE* out_;
  ProgressOptions options_;
  ProgressOptions::Mode mode_;
  std::string phase_;
  int64_t total_ = 0;
  int64_t next_check_ = INT64_MAX;
  int64_t check_interval_ = 1;
  int64_t last_check_step_ = 0;
  double last_check_time_ = 0.0;
  double phase_start_ = 0.0;
  double last_print_time_ = 0.0;
  double next_plain_fraction_ = 0.0;
  bool line_open_ = false;  // terminal: a line without newline is on screen
};

}  // namespace furrow
