#include "app/report_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "app/exit_codes.h"
#include "app/printf.h"
#include "app/report_load.h"
#include "app/study_folder.h"  // WriteFileAtomically
#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

std::string Cell(const BinStats& s) { return FormatEstimate(s.mean, s.se); }

// The paper's phi_d (degrees) at (A, V), or NaN when the case is not one of its nine.
double PaperPhiD(double angle_deg, double speed) {
  for (int v = 0; v < 3; ++v) {
    for (int a = 0; a < 3; ++a) {
      if (std::fabs(kPaperAngles[a] - angle_deg) < 1e-6 &&
          std::fabs(kPaperSpeeds[v] - speed) < 1e-9) {
        return kPaperPhiD[v][a];
      }
    }
  }
  return std::nan("");
}

std::vector<std::string> PhiDRow(const ReportCase& c) {
  const BinStats& phi = c.measures[kMeasurePhiD];
  const double paper = PaperPhiD(c.angle_deg, c.speed);
  std::string difference = "n/a";
  if (std::isfinite(paper) && std::isfinite(phi.mean) && std::isfinite(phi.se) && phi.se > 0.0) {
    difference = Printf("%+.1f SE", (phi.mean - paper) / phi.se);
  }
  return {Printf("%g", c.angle_deg),
          Printf("%g", c.speed),
          Printf("%lld", static_cast<long long>(phi.n)),
          Cell(phi),
          std::isfinite(paper) ? Printf("%g", paper) : "—",
          difference};
}

std::string CasesText(const ReportData& d) {
  int64_t complete = 0, runs = 0;
  for (const ReportCase& c : d.cases) {
    complete += c.complete;
    runs += c.runs;
  }
  std::string axes;
  for (const std::string& a : d.axes) axes += (axes.empty() ? "" : ", ") + ("`" + a + "`");
  return Printf(
      "Study `%s` (hash `%s`, furrow %s), read from `%s`: %zu cases (axes: %s) x %zu "
      "seeds, %lld of %lld runs complete. Every number below is computed from the "
      "study's files by `furrow report`; nothing is copied from the paper except the "
      "paper's own values, which are labelled as such.",
      d.name.c_str(), d.study_hash.c_str(), d.version.c_str(), d.study_dir.c_str(), d.cases.size(),
      axes.empty() ? "none" : axes.c_str(), d.seeds.size(), static_cast<long long>(complete),
      static_cast<long long>(runs));
}

std::vector<std::vector<std::string>> CaseRows(const ReportData& d) {
  std::vector<std::vector<std::string>> rows;
  for (const ReportCase& c : d.cases) {
    rows.push_back(
        {c.dir, Printf("%g", c.angle_deg), Printf("%g", c.speed),
         Printf("%lld / %lld", static_cast<long long>(c.complete), static_cast<long long>(c.runs)),
         Cell(c.measures[kMeasureDrag]), Cell(c.measures[kMeasureLift]),
         Cell(c.measures[kMeasureDragOverLift]), Printf("%.3f", std::tan(Radians(c.angle_deg))),
         Cell(c.measures[kMeasureRepose]), Cell(c.measures[kMeasureTheta]),
         Cell(c.measures[kMeasureWedgeMass])});
  }
  return rows;
}

}  // namespace

const std::vector<std::string> kPhiDTableHeader = {
    "A (deg)", "V (m/s)", "runs fitted", "φ_d ours (deg, ± SE)", "φ_d paper (deg)", "ours − paper"};

std::vector<std::vector<std::string>> PhiDTableRows(const ReportData& d) {
  std::vector<std::vector<std::string>> rows;
  std::set<int> shown;
  // The paper's grid first, in Table 1's order (speeds down from 0.2, angles across).
  for (int a = 0; a < 3; ++a) {
    for (int v = 2; v >= 0; --v) {
      const ReportCase* c = FindCase(d, kPaperAngles[a], kPaperSpeeds[v]);
      if (c) {
        rows.push_back(PhiDRow(*c));
        shown.insert(c->index);
      } else {
        rows.push_back({Printf("%g", kPaperAngles[a]), Printf("%g", kPaperSpeeds[v]), "0",
                        "not in the study", Printf("%g", kPaperPhiD[v][a]), "n/a"});
      }
    }
  }
  for (const ReportCase& c : d.cases) {
    if (!shown.count(c.index)) rows.push_back(PhiDRow(c));
  }
  return rows;
}

ReportDocument BuildReportDocument(const ReportData& d, const std::vector<ClaimResult>& claims,
                                   const std::vector<ReportFigure>& figures,
                                   const std::vector<std::string>& notes,
                                   const TestMargins& margins) {
  ReportDocument doc;
  doc.title = "furrow report: " + (d.name.empty() ? d.study_dir : d.name);
  doc.Paragraph(CasesText(d));
  doc.Paragraph(
      "The paper: Guo et al., the drag and lift on an inclined plate dragged through a granular "
      "bed (nine cases A = 30, 45, 60° x V = 0.02, 0.1, 0.2 m/s, each averaged over 50 runs). "
      "Forces are per metre of cylinder length (N/m); x is the plate's travel.");
  if (!notes.empty()) {
    doc.Heading(2, "What this study cannot show");
    doc.List(notes);
  }

  doc.Heading(2, "Cases");
  doc.Paragraph(
      "Mean over each case's complete runs ± one standard error of that mean. Forces "
      "over the whole travel; α_r over the second half of each run's travel; θ the "
      "measured shear band; the wedge mass at the end of the travel.");
  doc.Table({"case", "A (deg)", "V (m/s)", "runs", "drag (N/m)", "lift (N/m)", "drag / lift",
             "tan A", "α_r (deg)", "θ (deg)", "wedge mass (kg/m)"},
            CaseRows(d));

  doc.Heading(2, "Table 1: the dynamic friction angle φ_d");
  doc.Paragraph(
      "φ_d fitted by least squares of Eq. (6) to each run's total force over its "
      "travel (the run's summary.json), mean over seeds ± one standard error, next "
      "to the paper's Table 1. The last column is our mean minus the paper's value "
      "in our standard errors.");
  doc.Table(kPhiDTableHeader, PhiDTableRows(d));

  doc.Heading(2, "The paper's claims");
  doc.Paragraph(
      "Each verdict is computed from the ensemble by the test named in its row "
      "(rules below): holds, does not hold, or not resolved at this ensemble size.");
  std::vector<std::vector<std::string>> rows;
  for (size_t k = 0; k < claims.size(); ++k) {
    const ClaimResult& c = claims[k];
    rows.push_back({std::to_string(k + 1), c.claim, c.numbers, c.test, VerdictText(c.verdict)});
  }
  doc.Table({"#", "claim", "our numbers", "test", "verdict"}, rows);
  doc.Heading(3, "How the verdicts are computed");
  std::vector<std::string> rules = ReportRulesText(margins);
  doc.Paragraph(rules.front());
  doc.List({rules.begin() + 1, rules.end()});

  doc.Heading(2, "Figures");
  if (figures.empty()) doc.Paragraph("No figure could be drawn from this study (see above).");
  for (const ReportFigure& f : figures) doc.Figure(f.file, f.title, f.caption);
  return doc;
}

int ReportCommand(const ReportOptions& options) {
  const std::string out =
      options.out_dir.empty() ? (fs::path(options.study_dir) / "report").string() : options.out_dir;
  ReportData data = LoadReportData(options.study_dir, !options.quiet);
  std::error_code error;
  fs::create_directories(out, error);
  if (error || !fs::is_directory(out)) {
    throw InputError(out + ": cannot make the report folder" +
                     (error ? ": " + error.message() : std::string(": not a folder")));
  }
  std::vector<std::string> notes = data.notes;
  const std::vector<ReportFigure> figures = DrawReportFigures(data, out, &notes);
  const TestMargins margins;
  const std::vector<ClaimResult> claims = EvaluateClaims(data, margins);
  const ReportDocument doc = BuildReportDocument(data, claims, figures, notes, margins);
  const std::string md = (fs::path(out) / "report.md").string();
  const std::string html = (fs::path(out) / "report.html").string();
  WriteFileAtomically(md, RenderMarkdown(doc));
  WriteFileAtomically(html, RenderHtml(doc, out));
  if (!options.quiet) {
    int holds = 0, fails = 0;
    for (const ClaimResult& c : claims) {
      holds += c.verdict == Verdict::kHolds;
      fails += c.verdict == Verdict::kDoesNotHold;
    }
    std::printf("report: %s, %s and %zu figures; claims: %d hold, %d do not, %d not resolved\n",
                md.c_str(), html.c_str(), figures.size(), holds, fails,
                static_cast<int>(claims.size()) - holds - fails);
  }
  return kExitOk;
}

}  // namespace furrow
