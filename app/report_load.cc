#include "app/report_load.h"

#include <H5Cpp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "app/report_runs.h"
#include "app/run_analysis.h"
#include "app/scene_file.h"
#include "app/study_folder.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/units.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- study.h5 (layout in app/study_output.h) ----

std::string StringAttribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute a = object.openAttribute(name);
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

template <class T>
T NumberAttribute(const H5::H5Object& object, const std::string& name) {
  T value{};
  const H5::Attribute a = object.openAttribute(name);
  a.read(std::is_same_v<T, double> ? H5::PredType::NATIVE_DOUBLE : H5::PredType::NATIVE_INT64,
         &value);
  return value;
}

template <class T>
std::vector<T> Numbers(const H5::Group& group, const std::string& name) {
  const H5::DataSet set = group.openDataSet(name);
  std::vector<T> values(static_cast<size_t>(set.getSpace().getSimpleExtentNpoints()));
  const H5::PredType& type = std::is_same_v<T, double>     ? H5::PredType::NATIVE_DOUBLE
                             : std::is_same_v<T, uint64_t> ? H5::PredType::NATIVE_UINT64
                                                           : H5::PredType::NATIVE_INT64;
  if (!values.empty()) set.read(values.data(), type);
  return values;
}

std::vector<std::string> Strings(const H5::Group& group, const std::string& name) {
  const H5::DataSet set = group.openDataSet(name);
  const size_t n = static_cast<size_t>(set.getSpace().getSimpleExtentNpoints());
  std::vector<char*> pointers(n, nullptr);
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  if (n) set.read(pointers.data(), type);
  std::vector<std::string> out;
  for (char* p : pointers) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(type.getId(), set.getSpace().getId(), H5P_DEFAULT, pointers.data());
  return out;
}

EnsembleCurve Curve(const H5::Group& binned, const std::string& quantity) {
  EnsembleCurve c;
  const std::vector<double> begin = Numbers<double>(binned, "x_begin_m");
  const std::vector<double> end = Numbers<double>(binned, "x_end_m");
  const std::vector<double> mean = Numbers<double>(binned, quantity + "_mean");
  const std::vector<double> se = Numbers<double>(binned, quantity + "_se");
  const std::vector<int64_t> n = Numbers<int64_t>(binned, quantity + "_n");
  for (size_t k = 0; k < begin.size() && k < end.size() && k < mean.size(); ++k) {
    c.x.push_back(0.5 * (begin[k] + end[k]));
    c.stats.push_back({mean[k], k < se.size() ? se[k] : kNaN, k < n.size() ? n[k] : 0});
  }
  return c;
}

struct StoredRun {
  int64_t case_index = 0;
  uint64_t seed = 0;
  std::string path, status;
};

// The cases' curves and the runs' rows of study.h5.
void ReadStudyH5(const std::string& path, ReportData* data, std::vector<StoredRun>* runs) {
  H5::Exception::dontPrint();
  try {
    H5::FileAccPropList access;
    H5Pset_file_locking(access.getId(), false, true);
    const H5::H5File file(path, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, access);
    const H5::Group root = file.openGroup("/");
    data->version = StringAttribute(root, "version");
    const H5::Group cases = root.openGroup("cases");
    for (hsize_t i = 0; i < cases.getNumObjs(); ++i) {
      const H5::Group g = cases.openGroup(cases.getObjnameByIdx(i));
      ReportCase c;
      c.index = static_cast<int>(NumberAttribute<int64_t>(g, "index"));
      c.label = StringAttribute(g, "label");
      c.dir = fs::path(StringAttribute(g, "dir")).filename().string();
      c.travel = NumberAttribute<double>(g, "travel_m");
      c.runs = NumberAttribute<int64_t>(g, "run_count");
      c.complete = NumberAttribute<int64_t>(g, "runs_complete");
      const H5::Group curve = g.openGroup("curve");
      c.drag = Curve(curve, "drag");
      c.lift = Curve(curve, "lift");
      c.pile_height = Curve(curve, "pile_height");
      data->cases.push_back(std::move(c));
    }
    const H5::Group r = root.openGroup("runs");
    const std::vector<int64_t> case_of = Numbers<int64_t>(r, "case");
    const std::vector<uint64_t> seeds = Numbers<uint64_t>(r, "seed");
    const std::vector<std::string> paths = Strings(r, "path"), status = Strings(r, "status");
    for (size_t k = 0; k < case_of.size() && k < seeds.size() && k < paths.size(); ++k) {
      runs->push_back({case_of[k], seeds[k], paths[k], k < status.size() ? status[k] : ""});
    }
  } catch (const H5::Exception& e) {
    throw InputError(path + ": not a study ensemble furrow can read (" + e.getDetailMsg() +
                     "); `furrow merge` or `furrow study` writes it again");
  }
}

// ---- the runs ----

// The case's plate and bed: its first run's scene (they differ only by the seed).
std::optional<Model> CaseModel(const std::string& study_dir, const std::vector<StoredRun>& runs,
                               const ReportCase& c, std::string* problem) {
  for (const StoredRun& r : runs) {
    if (r.case_index != c.index) continue;
    const std::string path = (fs::path(study_dir) / r.path / kRunSceneName).string();
    SceneLoad load = LoadSceneFile(path);
    if (load.scene) return CompileModel(*load.scene);
    *problem = path + (load.errors.empty() ? ": cannot be read" : ": " + load.errors[0].Format());
  }
  if (problem->empty()) *problem = "no run";
  return std::nullopt;
}

bool IsFigure8Case(const ReportCase& c) {
  for (const auto& fc : kFigure8Cases) {
    if (std::fabs(c.angle_deg - fc[0]) < 1e-6 && std::fabs(c.speed - fc[1]) < 1e-9) return true;
  }
  return false;
}

// The map's running sums of log10 I over the runs.
struct MapSums {
  std::optional<InertialMap> map;
  std::vector<double> sum;
  std::vector<int> count;
  std::map<double, std::pair<double, std::vector<double>>> bands;  // from_d: to_d, shares

  void Add(const RunFigure8& f) {
    if (!map) {
      map.emplace();
      map->grid = f.field.grid;
      map->x = f.census.x;
      map->window = f.census.window;
      map->snapshot = f.snapshot;
      sum.assign(f.field.values.size(), 0.0);
      count.assign(f.field.values.size(), 0);
    }
    for (const InertialNumberCensus::Band& b : f.census.bands) {
      auto& band = bands[b.from_d];
      band.first = b.to_d;
      band.second.push_back(b.below);
    }
    if (f.field.values.size() != sum.size()) return;  // another grid: not averaged with it
    for (size_t k = 0; k < sum.size(); ++k) {
      const double v = f.field.values[k];
      if (!(v > 0.0) || !std::isfinite(v)) continue;
      sum[k] += std::log10(v);
      ++count[k];
    }
    ++map->runs;
  }

  void Finish() {
    if (!map) return;
    for (const auto& [from_d, band] : bands) {
      map->band_from_d.push_back(from_d);
      map->band_to_d.push_back(band.first);
      map->band_below.push_back(MeanAndStandardError(band.second));
    }
    map->mean_i.assign(sum.size(), kNaN);
    for (size_t k = 0; k < sum.size(); ++k) {
      if (count[k] > 0 && 2 * count[k] >= map->runs)
        map->mean_i[k] = std::pow(10.0, sum[k] / count[k]);
    }
  }
};

void ReadCaseRuns(const std::string& study_dir, const std::vector<StoredRun>& runs,
                  const Model& model, ReportCase* c, ReportData* data) {
  const int bins = static_cast<int>(c->drag.x.size());
  const bool figure8 = IsFigure8Case(*c);
  std::array<std::vector<double>, kCaseMeasures> values;
  std::vector<std::vector<double>> force(static_cast<size_t>(bins));
  MapSums map;
  int without_fields = 0;
  for (const StoredRun& r : runs) {
    if (r.case_index != c->index || r.status != "complete") continue;
    const std::string dir = (fs::path(study_dir) / r.path).string();
    const ReportRun run =
        ReadReportRun(dir, c->travel, std::max(bins, 1), Figure8Displacement(model), figure8);
    for (int q = 0; q < kCaseMeasures; ++q) values[q].push_back(run.measures[q]);
    for (int k = 0; k < bins && k < static_cast<int>(run.total_force.size()); ++k) {
      force[k].push_back(run.total_force[k]);
    }
    if (!run.figure8) ++without_fields;
    if (figure8 && run.figure8) map.Add(*run.figure8);
  }
  for (int q = 0; q < kCaseMeasures; ++q) c->measures[q] = MeanAndStandardError(values[q]);
  c->total_force.x = c->drag.x;
  for (const std::vector<double>& f : force)
    c->total_force.stats.push_back(MeanAndStandardError(f));
  if (without_fields > 0) {
    data->notes.push_back(c->label + ": " + std::to_string(without_fields) +
                          " run(s) without the inertial number at x = 6 d in run.h5 (the "
                          "study needs analysis.fields = [\"inertial_number\"])");
  }
  map.Finish();
  if (map.map) {
    map.map->case_index = c->index;
    map.map->model = model;
    data->maps.push_back(std::move(*map.map));
  }
}

}  // namespace

const CaseMeasureInfo& MeasureInfo(int measure) {
  static constexpr CaseMeasureInfo kInfo[kCaseMeasures] = {
      {"drag", "N/m"},
      {"lift", "N/m"},
      {"drag / lift", ""},
      {"angle of repose", "deg"},
      {"shear-band angle", "deg"},
      {"wedge mass", "kg/m"},
      {"phi_d", "deg"},
      {"share of the bed with I < 1e-3", ""},
      {"share of the far bed with I < 1e-3", ""},
      {"share near the plate with I > 1e-3", ""},
      {"median I near the plate", ""},
      {"distance from the plate where the bed turns quasi-static", "d"},
  };
  return kInfo[measure];
}

const ReportCase* FindCase(const ReportData& data, double angle_deg, double speed) {
  for (const ReportCase& c : data.cases) {
    if (std::fabs(c.angle_deg - angle_deg) < 1e-6 && std::fabs(c.speed - speed) < 1e-9) return &c;
  }
  return nullptr;
}

ReportData LoadReportData(const std::string& study_dir, bool progress) {
  std::error_code error;
  if (!fs::is_directory(study_dir, error)) {
    throw InputError(study_dir + ": not a folder (give the folder `furrow study` wrote)");
  }
  if (!fs::exists(fs::path(study_dir) / kStudyIndexName, error)) {
    throw InputError(study_dir + ": not a study folder: it has no " + kStudyIndexName +
                     " (give the folder `furrow study` or `furrow merge` wrote)");
  }
  ReportData data;
  data.study_dir = study_dir;
  StudyIndex index;
  try {
    index = ReadStudyIndex(study_dir);
  } catch (const IoError& e) {
    throw InputError(std::string("not a study folder: ") + e.what());
  }
  data.name = index.plan.name;
  data.study_hash = index.plan.study_hash;
  data.axes = index.plan.axes;
  data.seeds = index.plan.seeds;
  const std::string h5 = (fs::path(study_dir) / "study.h5").string();
  if (!fs::exists(h5, error)) {
    throw InputError(study_dir +
                     ": the study has no ensemble yet (no study.h5): run `furrow study` again "
                     "to finish it, or `furrow merge` its shards");
  }
  std::vector<StoredRun> runs;
  ReadStudyH5(h5, &data, &runs);
  std::vector<ReportCase> cases = std::move(data.cases);
  data.cases.clear();
  for (ReportCase& c : cases) {
    std::string problem;
    const std::optional<Model> model = CaseModel(study_dir, runs, c, &problem);
    if (!model) {
      data.notes.push_back(c.label + ": left out, its scene cannot be read (" + problem + ")");
      continue;
    }
    c.angle_deg = Degrees(model->plate.shape.angle);
    c.speed = model->plate.speed;
    c.wedge = WedgeModelFor(*model, Radians(30.0));
    if (progress) {
      std::fprintf(stderr, "furrow report: %s: reading %lld runs\n", c.label.c_str(),
                   static_cast<long long>(c.complete));
    }
    ReadCaseRuns(study_dir, runs, *model, &c, &data);
    if (c.complete < c.runs) {
      data.notes.push_back(c.label + ": " + std::to_string(c.complete) + " of " +
                           std::to_string(c.runs) + " runs complete; the others are left out");
    }
    data.cases.push_back(std::move(c));
  }
  return data;
}

}  // namespace furrow
