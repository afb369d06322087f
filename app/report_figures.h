// The report's figures after the paper's, drawn by furrow's renderer from a study's
// ensemble: Fig. 5 and 6 (drag and lift against x with bands of one standard error),
// Fig. 7 (F_d against F_l tan A), Fig. 8 (the inertial number at x = 6 d averaged over
// seeds, app/report_figure8.cc) and Fig. 10 (pile height and total force against the
// wedge model, per case). Each Build* returns the picture's plain description (nothing
// when the study lacks what it needs, with the reason in *why_not), so tests can look at
// it without rendering.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/report_data.h"
#include "render/canvas.h"

namespace furrow {

struct FigureSpec {
  std::string file;     // "fig5_speed.png"
  std::string title;    // "Fig. 5: ..."
  std::string caption;  // what is drawn and how the bands are made
  int width = 1600, height = 900;
  Canvas canvas;
};

// Fig. 5 (fixed = angle, level = 60) and Fig. 6 (fixed = speed, level = 0.1).
std::optional<FigureSpec> BuildForceFigure(const ReportData& data, bool fixed_angle, double level,
                                           std::string* why_not);
std::optional<FigureSpec> BuildRatioFigure(const ReportData& data, std::string* why_not);
std::optional<FigureSpec> BuildInertialFigure(const ReportData& data, std::string* why_not);
// Fig. 10 (a) pile height and (b) total force: one chart per case, angles across, speeds
// down.
std::optional<FigureSpec> BuildPileFigure(const ReportData& data, std::string* why_not);
std::optional<FigureSpec> BuildTotalForceFigure(const ReportData& data, std::string* why_not);

struct ReportFigure {
  std::string file, title, caption;
};

// Builds and renders every figure the data allows into dir (PNG); what could not be drawn
// goes to *notes. Throws IoError when a picture cannot be written, InputError when the
// renderer cannot start.
std::vector<ReportFigure> DrawReportFigures(const ReportData& data, const std::string& dir,
                                            std::vector<std::string>* notes);

}  // namespace furrow
