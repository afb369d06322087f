// Several runs in one frame: labels that tell them apart, a panel each with its caption,
// one chart of every run's drag (solid) and lift (dashed) on axes that hold still.
#include "app/side_by_side.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/scene_file.h"

namespace furrow {
namespace {

using ::testing::ElementsAre;

Model ModelWith(double angle, double speed) {
  const std::string text = "name = \"m\"\n[plate]\nangle = " + std::to_string(angle) +
                           "\ndepth = 0.08\nspeed = " + std::to_string(speed) +
                           "\n[render]\nlayers = [\"grains\", \"text\", \"chart\"]\n";
  const SceneLoad load = ParseSceneText(text, "m.toml");
  EXPECT_TRUE(load.scene);
  return CompileModel(*load.scene);
}

TEST(RunLabels, SayWhatDiffers) {
  const Model a = ModelWith(30, 0.1), b = ModelWith(60, 0.1), c = ModelWith(60, 0.2);
  EXPECT_THAT(RunLabels({&a, &b}), ElementsAre("A = 30°", "A = 60°"));
  EXPECT_THAT(RunLabels({&b, &c}), ElementsAre("V = 0.10 m/s", "V = 0.20 m/s"));
  EXPECT_THAT(RunLabels({&a, &c}), ElementsAre("A = 30°, V = 0.10 m/s", "A = 60°, V = 0.20 m/s"));
  EXPECT_THAT(RunLabels({&a, &a}), ElementsAre("run 1", "run 2"));
}

TEST(BuildSideBySide, PanelsCaptionsAndOneChart) {
  const Model a = ModelWith(30, 0.1), b = ModelWith(60, 0.1);
  RenderModel render;
  render.layers = kLayerGrains | kLayerText | kLayerChart;
  render.notes = {{0.0, 0.01, "the wedge forms"}};
  std::vector<ForceLogRow> rows;
  for (int k = 0; k <= 20; ++k) {
    ForceLogRow r;
    r.time = 0.01 * k;
    r.plate_x = 0.001 * k;
    r.drag = 10.0 * k;
    r.lift = -2.0 * k;
    rows.push_back(r);
  }
  std::vector<SideBySideRun> runs(2);
  for (int i = 0; i < 2; ++i) {
    runs[i].model = i == 0 ? &a : &b;
    runs[i].render = &render;
    runs[i].rows = &rows;
    runs[i].snapshot.container_width = 0.6;
    runs[i].snapshot.container_height = 0.3;
    runs[i].snapshot.plate_displacement = 0.005;
    runs[i].snapshot.time = 0.05;
    runs[i].snapshot.drag = 50.0;
  }
  const Canvas c = BuildSideBySide(runs, 0.005, {2, 1, 0.02, false});
  EXPECT_EQ(c.columns, 2);
  ASSERT_EQ(c.panels.size(), 2u);
  EXPECT_EQ(c.panels[0].title, "A = 30°, V = 0.10 m/s, Z = 80 mm");
  EXPECT_FALSE(c.panels[1].chart);  // the chart is the canvas's
  ASSERT_EQ(c.panels[1].texts.size(), 3u);
  EXPECT_EQ(c.panels[1].texts[1].text, "drag = 50.0 N/m");
  EXPECT_THAT(c.notes, ElementsAre("the wedge forms"));
  EXPECT_EQ(c.texts.at(0).text, "plate travel x = 5.0 mm");
  ASSERT_TRUE(c.chart);
  ASSERT_EQ(c.chart->series.size(), 4u);
  EXPECT_EQ(c.chart->series[0].label, "A = 30°");
  EXPECT_FALSE(c.chart->series[0].dashed);
  EXPECT_TRUE(c.chart->series[1].dashed);         // lift
  EXPECT_TRUE(c.chart->series[1].label.empty());  // one legend entry per run
  EXPECT_EQ(c.chart->series[0].x.size(), 6u);     // the log up to 5 mm
  // Axes of the whole runs: they do not move while the curves grow.
  EXPECT_DOUBLE_EQ(c.chart->x_max, 20.0);
  EXPECT_DOUBLE_EQ(c.chart->y_max, 200.0);
  EXPECT_DOUBLE_EQ(c.chart->y_min, -40.0);
}

}  // namespace
}  // namespace furrow
