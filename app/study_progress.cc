#include "app/study_progress.h"

#include <unistd.h>

#include <chrono>
#include <cmath>

namespace furrow {
namespace {

constexpr double kRedrawSeconds = 0.25;  // terminal
constexpr double kPlainSeconds = 30.0;   // plain: at least this often ...
constexpr int64_t kPlainParts = 10;      // ... and every tenth of the phase

}  // namespace

StudyProgress::StudyProgress(std::FILE* out, ProgressOptions::Mode mode,
                             std::function<double()> clock)
    : out_(out), mode_(ResolveProgressMode(out, mode)), clock_(std::move(clock)) {}

StudyProgress::~StudyProgress() { EndProgressLine(out_, line_open_); }

double StudyProgress::Now() const { return ProgressSeconds(clock_); }

std::string StudyProgress::Line(const std::string& phase, int64_t done, int64_t total,
                                int64_t skipped, int64_t failed, double elapsed, double eta) {
  std::string line = phase + " " + std::to_string(done) + "/" + std::to_string(total);
  std::string detail;
  if (skipped > 0) detail += std::to_string(skipped) + " skipped";
  if (failed > 0) detail += (detail.empty() ? "" : ", ") + std::to_string(failed) + " failed";
  if (!detail.empty()) line += " (" + detail + ")";
  return line + "  elapsed " + FormatDuration(elapsed) + "  ETA " + FormatDuration(eta);
}

void StudyProgress::Begin(const std::string& phase, int64_t total, int64_t skipped) {
  phase_ = phase;
  total_ = total;
  skipped_ = skipped;
  done_ = skipped;
  failed_ = 0;
  start_ = last_print_ = Now();
  next_part_ = total_ > 0 ? skipped_ * kPlainParts / total_ + 1 : 1;
  Print(false);
}

void StudyProgress::Done(bool failed) {
  ++done_;
  if (failed) ++failed_;
  if (mode_ == ProgressOptions::Mode::kTerminal) return Print(false);
  // In integers: done / total >= part / 10, without rounding 0.1 + 0.1 + 0.1 past 0.3.
  const bool part_reached = done_ * kPlainParts >= next_part_ * total_;
  if (mode_ == ProgressOptions::Mode::kPlain && done_ < total_ &&
      (part_reached || Now() - last_print_ >= kPlainSeconds)) {
    Print(false);
    while (next_part_ * total_ <= done_ * kPlainParts) ++next_part_;
  }
}

void StudyProgress::Note(const std::string& line) {
  if (mode_ == ProgressOptions::Mode::kSilent) return;
  if (line_open_) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "%s\n", line.c_str());
  line_open_ = false;
  if (mode_ == ProgressOptions::Mode::kTerminal && !phase_.empty()) Print(false);
  std::fflush(out_);
}

void StudyProgress::Tick() {
  if (phase_.empty()) return;
  const double since = Now() - last_print_;
  if ((mode_ == ProgressOptions::Mode::kTerminal && since >= kRedrawSeconds) ||
      (mode_ == ProgressOptions::Mode::kPlain && since >= kPlainSeconds)) {
    Print(false);
  }
}

void StudyProgress::End() {
  if (phase_.empty()) return;
  Print(true);
  phase_.clear();
}

void StudyProgress::Print(bool final_line) {
  if (mode_ == ProgressOptions::Mode::kSilent) return;
  const double now = Now();
  last_print_ = now;
  const double elapsed = now - start_;
  // The rate of this session's items only: those skipped took no time.
  const int64_t ran = done_ - skipped_;
  const double eta = final_line ? 0.0
                     : ran > 0  ? elapsed / double(ran) * double(total_ - done_)
                                : NAN;
  const std::string line = Line(phase_, done_, total_, skipped_, failed_, elapsed, eta);
  if (mode_ == ProgressOptions::Mode::kTerminal) {
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    line_open_ = true;
    if (final_line) {
      std::fputc('\n', out_);
      line_open_ = false;
    }
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

}  // namespace furrow
