// study.csv: the ensemble as text, one row per case and bin (app/study_output.h).
#include <charconv>
#include <cmath>
#include <string>

#include "app/study_output.h"

namespace furrow {
namespace {

// Shortest text that reads back to the same double; an empty field where there is no value.
void AppendNumber(std::string& out, double value) {
  if (!std::isfinite(value)) return;
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

std::string NumberText(double value) {
  std::string out;
  AppendNumber(out, value);
  return out;
}

// RFC 4180: a field with a comma, quote or line break is quoted, its quotes doubled.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void WriteStudyCsv(const std::string& path, const StudyIndex& index,
                   const StudyEnsemble& ensemble) {
  const StudyPlan& plan = index.plan;
  std::string out;
  auto comment = [&](const std::string& line) { out += "# " + line + "\n"; };
  comment("furrow study ensemble: " + plan.name + " (study hash " + plan.study_hash + ", furrow " +
          index.version + ")");
  comment("One row per case and travel bin. binning: curve = bins of the study's bin_width (" +
          NumberText(plan.bin_width) +
          " m, travel / bin_width rounded); window = the runs' summary.json travel windows; "
          "whole = the whole travel.");
  comment(
      "Each run is averaged over the bin first (its force-log rows with time >= 0, its "
      "analysed snapshots), then the case's complete runs: mean, and standard error se = "
      "sd / sqrt(n) with the sample sd (divisor n - 1), over the n runs that have a value. "
      "An empty field: no value (n = 0, or n = 1 for se).");
  comment(
      "drag: horizontal force on the plate opposing its motion, positive; lift: vertical, "
      "positive up; per m of cylinder length.");
  std::string columns =
      "case: index; case_dir: its runs are runs/<case_dir>/seed-*; then the case's value of "
      "each axis (as the study file writes it): ";
  for (size_t a = 0; a < plan.axes.size(); ++a) columns += (a ? ", " : "") + plan.axes[a];
  if (plan.axes.empty()) columns += "(none)";
  comment(columns + ";");
  comment(
      "binning; bin: index from 0; x_begin_m, x_end_m: the bin's travel (m); runs: of the "
      "case; runs_complete: those averaged;");
  std::string quantities;
  for (int q = 0; q < kEnsembleQuantities; ++q) {
    const EnsembleQuantityInfo& info = QuantityInfo(q);
    quantities +=
        std::string(q ? "; " : "") + info.name + " (" + info.units + "): " + info.description;
  }
  comment("<q>_mean_<unit>, <q>_se_<unit>, <q>_n for each quantity q: " + quantities + ".");
  comment(
      "Per-run numbers (path, status, window means, grain count, steps, wall time) are in "
      "study.h5 /runs.");

  out += "case,case_dir";
  for (const std::string& axis : plan.axes) {
    out += ',';
    out += CsvField(axis);
  }
  out += ",binning,bin,x_begin_m,x_end_m,runs,runs_complete";
  for (int q = 0; q < kEnsembleQuantities; ++q) {
    const EnsembleQuantityInfo& info = QuantityInfo(q);
    const std::string stem = info.name;
    out += "," + stem + "_mean_" + info.unit_suffix + "," + stem + "_se_" + info.unit_suffix + "," +
           stem + "_n";
  }
  out += "\n";

  // Fields appended one by one ("," then the text): GCC 12 warns falsely (-Wrestrict) on
  // "," + std::string temporaries.
  auto field = [&](const std::string& text) {
    out += ',';
    out += text;
  };
  for (const CaseEnsemble& e : ensemble.cases) {
    const StudyCase& c = plan.cases[e.case_index];
    std::string prefix = std::to_string(c.index);
    prefix += ',';
    prefix += CsvField(c.dir);
    for (const std::string& value : c.values) {
      prefix += ',';
      prefix += CsvField(value);
    }
    for (int b = 0; b < kBinnings; ++b) {
      const BinnedEnsemble& binned = e.binned[b];
      for (size_t k = 0; k < binned.x_begin.size(); ++k) {
        out += prefix;
        field(kBinningNames[b]);
        field(std::to_string(k));
        field(NumberText(binned.x_begin[k]));
        field(NumberText(binned.x_end[k]));
        field(std::to_string(e.runs.size()));
        field(std::to_string(e.complete));
        for (int q = 0; q < kEnsembleQuantities; ++q) {
          const BinStats& s = binned.stats[q][k];
          field(NumberText(s.mean));
          field(NumberText(s.se));
          field(std::to_string(s.n));
        }
        out += "\n";
      }
    }
  }
  WriteFileAtomically(path, out);
}

}  // namespace furrow
