// The wiring from a real run to what users see: a short run of the tiny scene (with its
// analysis) read back from its run.h5, its analysis recomputed by RunAnalysis, a frame
// built by BuildFrame and rendered against a golden image, the paper's figures written,
// and `furrow fit` replaying the run to the run's own phi_d.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "app/figures.h"
#include "app/frame_builder.h"
#include "app/frame_recorder.h"
#include "app/frame_schedule.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "app/run_file.h"
#include "app/run_replay.h"
#include "engine/model.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "tests/render/golden_check.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

struct Output {
  int code = -1;
  std::string text;
};

Output Furrow(const std::string& args) {
  Output out;
  FILE* pipe = popen((std::string(FURROW_BINARY) + " " + args + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.text.append(buf, n);
  const int status = pclose(pipe);
  out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// One run for the whole suite: the tiny scene, widened and deepened so that a band forms,
// over 7 cm of travel (past x = 6 d), on one thread (the numbers, and so the golden
// picture, are those of one thread count).
class RunWiring : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("furrow_wiring_test_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    const std::string scene = std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml";
    const Output out =
        Furrow("run " + scene + " -q --threads 1 -o " + Run() + " --set 'bed.cache_dir=\"" +
               (*dir_ / "cache").string() +
               "\"' --set container.width=0.3 --set bed.depth=0.08 --set plate.depth=0.04"
               " --set plate.travel=0.07 --set output.snapshot_interval=0.01"
               " --set 'analysis.fields=[\"inertial_number\"]' --set analysis.shear_band=true"
               " --set analysis.pile=true --set analysis.wedge_model=true --set analysis.fit=true");
    ASSERT_EQ(out.code, 0) << out.text;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Run() { return (*dir_ / "run").string(); }
  static nlohmann::json Summary() {
    std::ifstream in(Run() + "/summary.json");
    return nlohmann::json::parse(in);
  }
  static fs::path* dir_;
};
fs::path* RunWiring::dir_ = nullptr;

// The run's analysis, recomputed from what run.h5 keeps (one snapshot at a time).
struct Replayed {
  Model model;
  RenderModel render;
  std::vector<Snapshot> snapshots;
  std::vector<ForceLogRow> rows;
  std::optional<RunAnalysis> analysis;
  SnapshotAnalysis last;
};

Replayed Replay(const std::string& run_dir) {
  Replayed r;
  const std::string h5 = RunFilePath(run_dir);
  const Scene scene = SceneOfRun(h5);
  r.model = CompileModel(scene);
  r.render = CompileRender(scene);
  r.snapshots = RunFile::ReadSnapshots(h5);
  r.rows = RunFile::ReadSeries(h5);
  r.analysis.emplace(r.model);
  for (const Snapshot& s : r.snapshots) r.last = r.analysis->Analyse(s);
  return r;
}

TEST_F(RunWiring, RunAnalysisMeasuresTheRealRun) {
  Replayed r = Replay(Run());
  ASSERT_GE(r.snapshots.size(), 7u);
  const AnalysisSummary s = r.analysis->Summarise(r.rows);
  // A row per moving snapshot, with a band and a pile found in the later ones.
  EXPECT_EQ(s.snapshots.size(), r.snapshots.size() - 1);
  ASSERT_TRUE(s.band_angle.ok());
  EXPECT_GT(s.band_angle.value, 0.0);
  EXPECT_LT(s.band_angle.value, std::numbers::pi / 2);
  EXPECT_GT(s.band_angle.sigma, 0.0);
  ASSERT_TRUE(s.figure8.has_value());
  EXPECT_GE(s.figure8->x, Figure8Displacement(r.model) - 1e-9);
  EXPECT_GT(s.figure8->cells, 100);
  EXPECT_GE(s.figure8->below, 0.0);
  EXPECT_LE(s.figure8->below, 1.0);
  // The share of the bed below 1e-3 over the run: the mean of the late snapshots' shares
  // and its standard error. A single snapshot's share has no error of its own.
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const AnalysisRow& row : s.snapshots) {
    if (row.x < 0.5 * r.model.plate.travel || !std::isfinite(row.quasi_static)) continue;
    sum += row.quasi_static;
    sum2 += row.quasi_static * row.quasi_static;
    ++n;
  }
  ASSERT_GE(n, 2);
  const double mean = sum / n;
  EXPECT_EQ(s.quasi_static.samples, n);
  EXPECT_NEAR(s.quasi_static.value, mean, 1e-12);
  EXPECT_NEAR(s.quasi_static.sigma, std::sqrt((sum2 - n * mean * mean) / (n - 1) / n), 1e-9);
  RunAnalysis last_only(r.model);
  last_only.Analyse(r.snapshots.back());
  const AnalysisSummary one = last_only.Summarise(r.rows);
  EXPECT_EQ(one.quasi_static.samples, 1);
  EXPECT_DOUBLE_EQ(one.quasi_static.value, s.snapshots.back().quasi_static);
  EXPECT_TRUE(std::isnan(one.quasi_static.sigma));
  EXPECT_TRUE(std::isnan(one.far_quasi_static.sigma));
  // The summary's numbers come from the same code over windows; the replay, from single
  // snapshots: the same snapshots are measured, at the same travel.
  const nlohmann::json run = Summary()["extra"]["analysis"];
  ASSERT_EQ(run["snapshots"].size(), s.snapshots.size());
  for (size_t k = 0; k < s.snapshots.size(); ++k) {
    EXPECT_DOUBLE_EQ(run["snapshots"][k]["x_m"].get<double>(), s.snapshots[k].x) << k;
  }
}

TEST_F(RunWiring, BuildFrameOfTheRealRunMatchesItsGolden) {
  Replayed r = Replay(Run());
  r.render.layers = kLayerGrains | kLayerWalls | kLayerArrows | kLayerInertialNumber |
                    kLayerShearBand | kLayerPile | kLayerText | kLayerChart | kLayerScaleBar;
  const Frame frame = BuildFrame(r.model, r.render, r.snapshots.back(), r.rows, OverlaysOf(r.last));
  EXPECT_EQ(frame.circles.size(), r.snapshots.back().x.size());
  std::string error;
  auto renderer = Renderer::Create(640, 360, DefaultFontPath(), &error);
  ASSERT_TRUE(renderer) << error;
  Image image;
  ASSERT_EQ(renderer->Render(frame, &image), "");
  CheckGolden("run_frame", image);
}

TEST_F(RunWiring, TheFigureWritersDrawTheRealRun) {
  Replayed r = Replay(Run());
  const fs::path out = *dir_ / "figures";
  fs::create_directories(out);
  r.render.width = 640;
  r.render.height = 360;
  FrameRecorder recorder(r.render, out.string(), FrameSchedule(r.render, r.model.plate.speed));
  ASSERT_TRUE(recorder.ok()) << recorder.error();
  const AnalysisSummary s = r.analysis->Summarise(r.rows);
  // Fig. 8 from the census's snapshot.
  int k8 = 0;
  while (r.snapshots[k8].plate_displacement < s.figure8->x - 1e-12) ++k8;
  RunAnalysis one(r.model);
  const SnapshotAnalysis at8 = one.Analyse(r.snapshots[k8]);
  const std::string fig8 =
      WriteFigure8(r.model, r.render, recorder, r.snapshots[k8], at8, *s.figure8, out.string());
  ASSERT_EQ(fig8, (out / "fig8_inertial_number.png").string());
  const std::vector<std::string> fig10 = WriteFigure10(
      r.model, r.render, recorder, r.snapshots.back(), r.last, r.rows, s, out.string());
  ASSERT_TRUE(s.wedge && s.wedge->fit.ok) << (s.wedge ? s.wedge->fit.message : "no wedge");
  EXPECT_THAT(fig10, ::testing::Contains((out / "fig10b_total_force.png").string()));
  for (const std::string& path : std::vector<std::string>{fig8, fig10.back()}) {
    Image image;
    ASSERT_EQ(ReadPng(path, &image), "") << path;
    EXPECT_EQ(image.width, 640) << path;
    EXPECT_EQ(image.height, 360) << path;
  }
}

TEST_F(RunWiring, FitReplaysTheRunToItsOwnPhiD) {
  const nlohmann::json fit = Summary()["extra"]["analysis"]["wedge_model"]["fit"];
  ASSERT_TRUE(fit["ok"].get<bool>()) << fit.dump();
  const Output out = Furrow("fit " + Run());
  ASSERT_EQ(out.code, 0) << out.text;
  char expected[64];
  std::snprintf(expected, sizeof expected, "phi_d = %.2f +- %.2f deg",
                fit["phi_d_deg"].get<double>(), fit["sigma_phi_d_deg"].get<double>());
  EXPECT_THAT(out.text, ::testing::HasSubstr(expected));
  // --repose replaces the measured alpha_r, and the fit moves with it.
  const Output other = Furrow("fit " + Run() + " --repose 30");
  ASSERT_EQ(other.code, 0) << other.text;
  EXPECT_THAT(other.text, ::testing::HasSubstr("alpha_r = 30.0 deg"));
  EXPECT_THAT(other.text, ::testing::Not(::testing::HasSubstr(expected)));
}

// run.h5 keeps every field the inertial number was made of, unless the scene asks for
// only the fields it names (output.fields = "asked": a study's runs).
TEST_F(RunWiring, RunH5KeepsEveryComputedFieldByDefault) {
  const std::string h5 = RunFilePath(Run());
  EXPECT_THAT(RunFile::FieldNames(h5, 1),
              ::testing::IsSupersetOf({"inertial_number", "pressure", "shear_rate", "stress_xy",
                                       "vx", "density", "packing_fraction"}));
}

TEST(RunFields, AskedKeepsOnlyTheFieldsTheSceneNames) {
  const fs::path dir =
      fs::temp_directory_path() / ("furrow_asked_fields_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string scene = std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml";
  const Output out =
      Furrow("run " + scene + " -q --threads 1 -o " + (dir / "run").string() +
             " --set 'bed.cache_dir=\"" + (dir / "cache").string() + "\"'" +
             " --set 'analysis.fields=[\"inertial_number\"]'" + " --set 'output.fields=\"asked\"'");
  ASSERT_EQ(out.code, 0) << out.text;
  const std::string h5 = RunFilePath((dir / "run").string());
  ASSERT_GE(RunFile::SnapshotCount(h5), 2);
  for (int k = 0; k < RunFile::SnapshotCount(h5); ++k) {
    EXPECT_THAT(RunFile::FieldNames(h5, k), ::testing::ElementsAre("inertial_number")) << k;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace furrow
