// `furrow tradeoff STUDY.toml... [-o DIR] [--jobs N]`: the speed-against-accuracy
// measurement (issue 11) as one command anyone can rerun. Each study file varies one knob
// (its last axis; its first value the reference): the command runs each study as `furrow
// study` would, into DIR/<study name> (finished runs are kept, so a rerun only redoes what
// changed), then compares every case with its reference (app/tradeoff.h) and writes
//   DIR/tradeoff.md    the tables: cost, and each quantity's error with its standard error
//   DIR/tradeoff.csv   the same numbers, one line per case and quantity, with 95 % intervals
//   DIR/tradeoff.png   the chart of error against cost with the Pareto front, drawn by
//                      furrow's renderer
// `make tradeoff` runs it on scenes/studies/tradeoff_*.toml; docs/TRADEOFF.md reads it.
#pragma once

#include <string>
#include <vector>

namespace furrow {

struct TradeoffOptions {
  std::vector<std::string> studies;  // study files
  std::string out_dir = "out/tradeoff";
  int jobs = 0;        // processes at once; 0 = the cores
  bool quiet = false;  // no progress lines
};

// Exit codes: 0 written; 2 a bad study file or options (nothing run); 3 a study lost runs or
// an output could not be written.
int TradeoffCommand(const TradeoffOptions& options);

}  // namespace furrow
