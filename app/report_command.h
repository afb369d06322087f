// `furrow report STUDY_DIR [-o DIR]`: the paper's figures, Table 1 and its claims checked
// against a study's ensemble, written to DIR (default STUDY_DIR/report):
//   report.md     the report in Markdown, the figures linked as the PNG files next to it;
//   report.html   the same, one self-contained page (figures as base64 data URIs, inline
//                 style, nothing fetched from a network);
//   fig*.png      Figs. 5, 6, 7, 8 and 10 (a, b), drawn by furrow's renderer.
// What the study cannot show (a case it lacks, a field its runs did not store) is said in
// the report, never left out silently.
#pragma once

#include <string>
#include <vector>

#include "app/report_claims.h"
#include "app/report_data.h"
#include "app/report_document.h"
#include "app/report_figures.h"

namespace furrow {

struct ReportOptions {
  std::string study_dir;
  std::string out_dir;  // "" = study_dir/report
  bool quiet = false;   // no progress lines
};

// Table 1: one row per case of the paper's grid (A x V, missing ones said), then the
// study's other cases: A, V, runs, our phi_d with its standard error, the paper's, and the
// difference in standard errors.
std::vector<std::vector<std::string>> PhiDTableRows(const ReportData& data);
extern const std::vector<std::string> kPhiDTableHeader;

// The report's content from the ensemble, the claims' verdicts and the drawn figures.
ReportDocument BuildReportDocument(const ReportData& data, const std::vector<ClaimResult>& claims,
                                   const std::vector<ReportFigure>& figures,
                                   const std::vector<std::string>& notes,
                                   const TestMargins& margins);

// Exit codes: 0 written; 2 STUDY_DIR is not a finished study folder or DIR cannot be made
// (nothing written); 3 a run's file could not be read or a file not written.
int ReportCommand(const ReportOptions& options);

}  // namespace furrow
