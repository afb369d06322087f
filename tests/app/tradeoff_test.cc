// The trade-off table's arithmetic on synthetic ensembles with known answers, the Pareto
// front, the chart's description, and the quality presets and the neighbour skin as scene keys.
#include "app/tradeoff.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "app/bed_cache.h"
#include "app/quality_presets.h"
#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/time_step.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Two speeds x two knob values; case i has drag mean d[i] +- se[i] over the travel, and a
// two-bin drag curve of bins b0[i], b1[i] with standard error 1 each.
struct Synthetic {
  ReportData data;
  StudyIndex index;
  std::vector<TradeoffCost> costs;
};

Synthetic TwoByTwo() {
  Synthetic s;
  s.index.plan.name = "trial";
  s.index.plan.axes = {"plate.speed", "time.dt"};
  const std::vector<std::vector<std::string>> values = {
      {"0.1", "1e-5"}, {"0.1", "5e-5"}, {"0.2", "1e-5"}, {"0.2", "5e-5"}};
  const double drag[] = {100.0, 110.0, 200.0, 201.0};
  const double drag_se[] = {3.0, 4.0, 2.0, 2.0};
  const double b0[] = {80.0, 100.0, 150.0, 150.0};
  const double b1[] = {120.0, 114.0, 250.0, 260.0};
  const double wall[] = {10.0, 2.0, 5.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    StudyCase sc;
    sc.index = i;
    sc.values = values[size_t(i)];
    s.index.plan.cases.push_back(sc);
    ReportCase rc;
    rc.index = i;
    rc.measures[kMeasureDrag] = {drag[i], drag_se[i], 10};
    rc.drag.x = {0.01, 0.03};
    rc.drag.stats = {{b0[i], 1.0, 10}, {b1[i], 1.0, 10}};
    s.data.cases.push_back(rc);
    TradeoffCost cost;
    cost.wall_s = wall[i];
    cost.wall_se = 0.0;
    cost.steps = 1000.0 / (i + 1);
    cost.grain_steps = cost.steps * 100.0;
    cost.runs = 10;
    s.costs.push_back(cost);
  }
  return s;
}

TEST(Tradeoff, EachCaseIsComparedWithTheReferenceAtTheSameOtherValues) {
  const Synthetic s = TwoByTwo();
  const TradeoffStudy t = CompareWithReference(s.data, s.index, s.costs, {100, 100, 100, 100});
  EXPECT_EQ(t.knob, "time.dt");
  ASSERT_EQ(t.quantities.size(), 1u);  // only the drag is in the synthetic cases
  EXPECT_EQ(t.quantities[0].name, "drag");
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_TRUE(t.rows[0].reference);
  EXPECT_FALSE(t.rows[1].reference);
  EXPECT_TRUE(t.rows[2].reference);
  EXPECT_EQ(t.rows[3].context, "plate.speed=0.2");

  // Case 1 against case 0: (110 - 100) / 100 = +10 %, se sqrt(3^2 + 4^2) / 100 = 5 %.
  const TradeoffError& e1 = t.rows[1].errors[0];
  EXPECT_DOUBLE_EQ(e1.mean, 0.10);
  EXPECT_DOUBLE_EQ(e1.mean_se, 0.05);
  // Its worst window, relative to the reference's mean over the travel (100): bin 0 is
  // +20 %, bin 1 -6 %; se sqrt(2) / 100.
  EXPECT_DOUBLE_EQ(e1.worst, 0.20);
  EXPECT_DOUBLE_EQ(e1.worst_se, std::sqrt(2.0) / 100.0);
  EXPECT_DOUBLE_EQ(e1.worst_x, 0.01);
  EXPECT_DOUBLE_EQ(t.rows[1].cost_ratio, 0.2);
  EXPECT_DOUBLE_EQ(t.rows[1].grain_steps_ratio, 0.5);

  // Case 3 against case 2 (not against case 0): +0.5 %, worst window +10 / 200 = +5 %.
  const TradeoffError& e3 = t.rows[3].errors[0];
  EXPECT_DOUBLE_EQ(e3.mean, 0.005);
  EXPECT_DOUBLE_EQ(e3.worst, 0.05);
  EXPECT_DOUBLE_EQ(t.rows[3].cost_ratio, 0.2);
  EXPECT_DOUBLE_EQ(t.rows[3].grain_steps_ratio, 0.75);
}

TEST(Tradeoff, TheTableMarksOnlyAResolvedErrorAsSystematic) {
  Synthetic s = TwoByTwo();
  const std::string resolved =
      TradeoffMarkdown({CompareWithReference(s.data, s.index, s.costs, {})});
  EXPECT_THAT(resolved, HasSubstr("| ref: 100 ± 3 N/m | ref |"));  // the reference's own value
  // +10 % +- 5 % is two standard errors: not more than two, so not marked.
  EXPECT_THAT(resolved, HasSubstr("+10.0 % ± 5.0 % |"));
  s.data.cases[1].measures[kMeasureDrag].mean = 111.0;  // +11 % +- 5 %: resolved
  const std::string marked = TradeoffMarkdown({CompareWithReference(s.data, s.index, s.costs, {})});
  EXPECT_THAT(marked, HasSubstr("+11.0 % ± 5.0 % **systematic**"));
  EXPECT_THAT(marked, HasSubstr("+0.5 % ± 1.4 % |"));  // case 3: sqrt(2^2 + 2^2) / 200
  EXPECT_THAT(marked, Not(HasSubstr("+0.5 % ± 1.4 % **")));
}

TEST(Tradeoff, TheEnsembleSizeTableScalesOneRunsScatter) {
  const Synthetic s = TwoByTwo();
  const std::string md = TradeoffMarkdown({CompareWithReference(s.data, s.index, s.costs, {})});
  // Case 0: se 3 N/m over 10 seeds is one run's sd 3 sqrt(10) = 9.49 N/m, 9.5 % of 100 N/m;
  // its windows' se 1 N/m, sd 3.2 %; n seeds give sd / sqrt(n).
  EXPECT_THAT(md, HasSubstr("| trial | plate.speed=0.1 | 10 | 9.5 % | 3.2 % | "
                            "9.5 / 4.2 / 3.0 / 2.1 / 1.3 % | 3.2 / 1.4 / 1.0 / 0.7 / 0.4 % |"));
}

TEST(Tradeoff, ThePresetsTableGivesSpeedUpsAgainstTheReference) {
  Synthetic s = TwoByTwo();
  s.index.plan.axes.back() = "quality";
  const std::string md = TradeoffMarkdown({CompareWithReference(s.data, s.index, s.costs, {})});
  EXPECT_THAT(md, HasSubstr("### The presets"));
  EXPECT_THAT(md, HasSubstr("| 5.00x ± 0.00 |"));  // 10 s / 2 s
}

TEST(Tradeoff, AStudyWithoutAxesHasNoKnob) {
  Synthetic s = TwoByTwo();
  s.index.plan.axes.clear();
  EXPECT_THROW(CompareWithReference(s.data, s.index, s.costs, {}), InputError);
}

TEST(Tradeoff, TheParetoFrontKeepsOnlyPointsNothingBeats) {
  const double nan = std::nan("");
  const std::vector<std::pair<double, double>> points = {
      {0.3, 4.0}, {0.1, 5.0}, {1.0, 0.0}, {0.2, 3.0}, {0.05, nan}, {0.2, 3.5}, {2.0, 0.0}};
  // Cheapest first: 0.1 (5), then 0.2 (3) beats it, 0.3 (4) and 0.2 (3.5) are beaten,
  // then the reference (1, 0); (2, 0) costs more for the same error.
  EXPECT_EQ(ParetoFront(points), (std::vector<size_t>{1, 3, 2}));
  EXPECT_TRUE(ParetoFront({}).empty());
}

TEST(Tradeoff, TheChartHasAPanelPerSpeedWithALogCostAxisAndTheFront) {
  const Synthetic s = TwoByTwo();
  const Canvas canvas = TradeoffChart({CompareWithReference(s.data, s.index, s.costs, {})});
  ASSERT_EQ(canvas.charts.size(), 2u);  // plate.speed = 0.1 and 0.2
  EXPECT_EQ(canvas.columns, 2);
  const Chart& c = canvas.charts[0];
  EXPECT_TRUE(c.x_log);
  EXPECT_THAT(c.title, HasSubstr("plate.speed=0.1"));
  EXPECT_DOUBLE_EQ(c.x_min, 1.0);  // whole decades around 2 s and 10 s
  EXPECT_DOUBLE_EQ(c.x_max, 10.0);
  ASSERT_EQ(c.series.size(), 3u);  // time.dt, the references, the front
  const ChartSeries& points = c.series[0];
  EXPECT_EQ(points.x, (std::vector<double>{2.0}));
  EXPECT_DOUBLE_EQ(points.y[0], 10.0);
  EXPECT_DOUBLE_EQ(points.y_err[0], 1.96 * 5.0);
  EXPECT_EQ(c.series[1].x, (std::vector<double>{10.0}));  // the reference, at zero error
  const ChartSeries& front = c.series.back();
  EXPECT_EQ(front.label, "Pareto front");
  EXPECT_EQ(front.x, (std::vector<double>{2.0, 10.0}));
  // At 0.2 m/s: (1 s, 0.5 %) and the reference (5 s, 0).
  const ChartSeries& fast = canvas.charts[1].series.back();
  EXPECT_EQ(fast.x, (std::vector<double>{1.0, 5.0}));
  EXPECT_DOUBLE_EQ(fast.y[0], 0.5);
}

TEST(Tradeoff, TheChartLeavesOutKnobsThatRunTheSameRuns) {
  Synthetic s = TwoByTwo();
  for (TradeoffCost& c : s.costs) c.grain_steps = 5e6;  // e.g. the log interval
  const Canvas canvas = TradeoffChart({CompareWithReference(s.data, s.index, s.costs, {})});
  EXPECT_TRUE(canvas.charts.empty());  // nothing left to draw
}

// The quality presets, through the scene parser.
constexpr const char* kScene =
    "name = \"q\"\n"
    "[plate]\nangle = 60\ndepth = 0.08\nspeed = 0.1\n";

Scene Parsed(const std::string& text, SceneLoad* out = nullptr) {
  SceneLoad load = ParseSceneText(text, "q.toml", {});
  if (out) *out = load;
  EXPECT_TRUE(load.scene.has_value());
  return load.scene.value_or(Scene{});
}

TEST(QualityPresets, TheSchemaOffersExactlyThePresets) {
  const TableSpec& top = SceneSchema().front();
  const KeySpec* quality = top.Find("quality");
  ASSERT_NE(quality, nullptr);
  std::vector<std::string_view> names;
  for (const QualityPreset& p : QualityPresets()) names.push_back(p.name);
  EXPECT_EQ(quality->choices, names);
}

TEST(QualityPresets, APresetSetsWhatTheSceneLeavesOut) {
  const Scene plain = Parsed(kScene);
  const Scene preview = Parsed(std::string("quality = \"preview\"\n") + kScene);
  EXPECT_DOUBLE_EQ(plain.time.dt_fraction, 0.07);
  EXPECT_DOUBLE_EQ(preview.time.dt_fraction, 0.45);
  EXPECT_DOUBLE_EQ(preview.grains.mean_radius, 0.0075);
  EXPECT_EQ(preview.analysis.grid_nx, 100);
  EXPECT_EQ(preview.analysis.grid_ny, 50);
  EXPECT_EQ(preview.render.width, 640);
  EXPECT_EQ(preview.render.height, 360);
  const Scene paper = Parsed(std::string("quality = \"paper\"\n") + kScene);
  EXPECT_DOUBLE_EQ(paper.time.dt_fraction, 0.272);
  EXPECT_DOUBLE_EQ(paper.grains.mean_radius, 0.005);
  // The paper's 6.2e-5 s, within the 0.1 % its 0.272 rounds off.
  EXPECT_NEAR(SceneTimeStep(paper), 6.2e-5, 6.2e-8);
}

TEST(QualityPresets, AKeyTheSceneGivesOverridesThePreset) {
  const Scene s = Parsed(std::string("quality = \"preview\"\n") + kScene +
                         "[grains]\nradius = 0.006\n[time]\ndt = 5e-5\n");
  EXPECT_DOUBLE_EQ(s.grains.mean_radius, 0.006);
  EXPECT_DOUBLE_EQ(s.time.dt, 5e-5);  // dt given: the preset's fraction is not used
  EXPECT_DOUBLE_EQ(SceneTimeStep(s), 5e-5);
  EXPECT_EQ(s.render.width, 640);  // what the scene leaves out still comes from the preset
  const SceneLoad over = ParseSceneText(std::string("quality = \"fast\"\n") + kScene, "q.toml",
                                        {"time.dt_fraction=0.1"});
  ASSERT_TRUE(over.scene.has_value());
  EXPECT_DOUBLE_EQ(over.scene->time.dt_fraction, 0.1);
}

TEST(QualityPresets, ThePresetsStepIsNotWarnedButTheSameStepGivenIs) {
  SceneLoad preset, given;
  Parsed(std::string("quality = \"fast\"\n") + kScene, &preset);
  Parsed(std::string(kScene) + "[time]\ndt_fraction = 0.45\n", &given);
  EXPECT_TRUE(preset.warnings.empty());
  ASSERT_EQ(given.warnings.size(), 1u);
  EXPECT_THAT(given.warnings[0].Format(), HasSubstr("above 0.3 t_c"));
}

TEST(QualityPresets, AProblemWithAPresetsValueSaysWhereItCameFrom) {
  // Preview's 7.5 mm grains in a bed 3 cm deep: about 84 grains, warned and blamed on the
  // preset's radius, at the quality line.
  const SceneLoad load = ParseSceneText(
      "name = \"q\"\nquality = \"preview\"\n[plate]\nangle = 60\ndepth = 0.015\nspeed = 0.1\n"
      "[bed]\ndepth = 0.03\n",
      "q.toml", {});
  ASSERT_TRUE(load.errors.empty()) << load.errors[0].Format();
  std::string all;
  for (const SceneIssue& i : load.warnings) all += i.Format() + "\n";
  EXPECT_THAT(all, HasSubstr("q.toml:2:11: quality: \"preview\" sets grains.radius = 0.0075: "
                             "the bed holds only about 84 grains"));
  EXPECT_THAT(all, HasSubstr("(give grains.radius in the scene to override the preset)"));
}

TEST(NeighborSkin, TheSkinIsAFractionOfTheMeanRadiusAndNotPartOfTheBedsKey) {
  const Scene plain = Parsed(kScene);
  const Scene wide = Parsed(std::string(kScene) + "[neighbors]\nskin = 1.0\n");
  EXPECT_DOUBLE_EQ(CompileModel(plain).skin, 0.35 * 0.005);
  EXPECT_DOUBLE_EQ(CompileModel(wide).skin, 1.0 * 0.005);
  // The skin changes no grain's motion (Simulation.TheNeighbourSkinChangesNoGrainsMotion):
  // beds prepared with any skin are the same bed.
  EXPECT_EQ(BedCacheKey(plain), BedCacheKey(wide));
  SceneLoad bad;
  bad = ParseSceneText(std::string(kScene) + "[neighbors]\nskin = 0\n", "q.toml", {});
  ASSERT_FALSE(bad.errors.empty());
  EXPECT_THAT(bad.errors[0].Format(), HasSubstr("q.toml:7:8: neighbors.skin"));
}

}  // namespace
}  // namespace furrow
