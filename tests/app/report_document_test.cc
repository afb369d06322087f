// The report's two renderings of one document (app/report_document.h) and the figures'
// plain descriptions from a synthetic ensemble (app/report_figures.h), without rendering.
#include "app/report_document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "app/report_command.h"
#include "app/report_figures.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ReportDocument, Base64IsRfc4648) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\x89PNG\0\xff", 6)), "iVBORwD/");
}

class ReportDocumentFiles : public testing_support::TestFolder {};

TEST_F(ReportDocumentFiles, MarkdownAndHtmlCarryTheSameContentEscaped) {
  ReportDocument doc;
  doc.title = "t <1>";
  doc.Heading(2, "Claims");
  doc.Paragraph("a `code` & more");
  doc.Table({"claim", "verdict"}, {{"x | y", "holds"}, {"z", "does not hold"}});
  doc.Figure("fig.png", "Fig. 1", "caption");
  doc.Figure("missing.png", "Fig. 2", "none");
  {
    std::ofstream png(dir_ / "fig.png", std::ios::binary);
    png << "foo";
  }
  const std::string md = RenderMarkdown(doc);
  EXPECT_THAT(md, HasSubstr("| x \\| y | holds |"));
  EXPECT_THAT(md, HasSubstr("![Fig. 1](fig.png)"));
  const std::string html = RenderHtml(doc, dir_.string());
  EXPECT_THAT(html, HasSubstr("<title>t &lt;1&gt;</title>"));
  EXPECT_THAT(html, HasSubstr("a <code>code</code> &amp; more"));
  EXPECT_THAT(html, HasSubstr("<td class=\"holds\">holds</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"fails\">does not hold</td>"));
  EXPECT_THAT(html, HasSubstr("src=\"data:image/png;base64,Zm9v\""));
  EXPECT_THAT(html, HasSubstr("missing.png could not be read"));
  EXPECT_THAT(html, Not(HasSubstr("http")));
}

// Two angles x two speeds, three runs each, a rising force curve with an error.
ReportData FourCases() {
  ReportData d;
  int index = 0;
  for (double a : {45.0, 60.0}) {
    for (double v : {0.1, 0.2}) {
      ReportCase c;
      c.index = index;
      c.dir = "case-00" + std::to_string(index++);
      c.angle_deg = a;
      c.speed = v;
      c.runs = c.complete = 3;
      for (int k = 0; k < 5; ++k) {
        c.drag.x.push_back(0.01 * k);
        c.drag.stats.push_back({10.0 + k, 0.5, 3});
      }
      c.lift = c.drag;
      c.total_force = c.drag;
      for (BinStats& m : c.measures) m = {1.0, 0.1, 3};
      c.measures[kMeasurePhiD] = {20.0, 1.0, 3};
      d.cases.push_back(c);
    }
  }
  return d;
}

TEST(ReportFigures, ForceFiguresCarryBandsOfOneStandardError) {
  const ReportData d = FourCases();
  std::string why;
  const auto fig5 = BuildForceFigure(d, true, 60.0, &why);
  ASSERT_TRUE(fig5) << why;
  ASSERT_EQ(fig5->canvas.charts.size(), 2u);
  const ChartSeries& s = fig5->canvas.charts[0].series.at(0);
  ASSERT_EQ(s.band_lo.size(), s.x.size());
  EXPECT_DOUBLE_EQ(s.band_hi[2] - s.band_lo[2], 1.0);   // mean ± 0.5
  EXPECT_EQ(fig5->canvas.charts[0].series.size(), 2u);  // V = 0.1 and 0.2
  // No case at A = 30: Fig. 5 at 30 degrees says so instead of drawing nothing.
  EXPECT_FALSE(BuildForceFigure(d, true, 30.0, &why));
  EXPECT_THAT(why, HasSubstr("A = 30"));
  const auto fig7 = BuildRatioFigure(d, &why);
  ASSERT_TRUE(fig7) << why;
  EXPECT_TRUE(fig7->canvas.charts[0].series[0].markers);
  EXPECT_EQ(fig7->canvas.charts[0].series[0].y_err.size(), 2u);
}

TEST(ReportFigures, TableOneListsThePapersNineCasesThenTheOthers) {
  ReportData d = FourCases();
  ReportCase other = d.cases.back();
  other.index = 4;
  other.angle_deg = 50.0;
  d.cases.push_back(other);
  const auto rows = PhiDTableRows(d);
  ASSERT_EQ(rows.size(), 9u + 1u);
  EXPECT_EQ(rows.back()[0], "50");
  EXPECT_EQ(rows.back()[4], "—");                  // not one of the paper's
  EXPECT_EQ(rows.front()[3], "not in the study");  // A = 30, V = 0.02
  // A = 60, V = 0.2: ours 20.0 ± 1.0 against the paper's 20.
  bool found = false;
  for (const auto& row : rows) {
    if (row[0] == "60" && row[1] == "0.2") {
      found = true;
      EXPECT_EQ(row[3], "20.0 ± 1.0");
      EXPECT_EQ(row[4], "20");
      EXPECT_EQ(row[5], "+0.0 SE");
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace furrow
