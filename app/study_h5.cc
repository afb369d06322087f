// study.h5: the ensemble in HDF5 (layout in app/study_output.h).
#include <H5Cpp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "app/run_file.h"  // IoError
#include "app/study_output.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kFormat = "furrow study ensemble 1";
constexpr const char* kMethod =
    "each run is averaged over the travel bin first (force-log rows with time >= 0; analysed "
    "snapshots of summary.json), then the case's complete runs in seed order: mean, standard "
    "error se = sd / sqrt(n) with the sample sd (divisor n - 1), n = runs with a value; NaN "
    "where there is none (se: n < 2)";
constexpr const char* kBinningsText =
    "curve: bins of bin_width (travel / bin_width rounded); window: the runs' summary.json "
    "travel windows (output.windows); whole: the whole travel";

H5::StrType VarString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

void StringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type = VarString();
  object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

void DoubleAttribute(H5::H5Object& object, const std::string& name, double value) {
  object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_DOUBLE, &value);
}

void Int64Attribute(H5::H5Object& object, const std::string& name, int64_t value) {
  object.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT64, &value);
}

// An axis value as the attribute of its type: integers and booleans as int64, numbers as
// double, strings as strings, anything else as its TOML text.
void ValueAttribute(H5::H5Object& object, const std::string& name, const std::string& text) {
  try {
    const toml::table parsed = toml::parse("v = " + text);
    const toml::node& v = *parsed.get("v");
    if (v.is_integer()) return Int64Attribute(object, name, *v.value<int64_t>());
    if (v.is_boolean()) return Int64Attribute(object, name, *v.value<bool>() ? 1 : 0);
    if (v.is_floating_point()) return DoubleAttribute(object, name, *v.value<double>());
    if (v.is_string())
      return StringAttribute(object, name, std::string(*v.value<std::string_view>()));
  } catch (const toml::parse_error&) {
  }
  StringAttribute(object, name, text);
}

// Creation lists without modification times, so that the same ensemble writes the same bytes.
H5::DSetCreatPropList Untimed() {
  H5::DSetCreatPropList list;
  H5Pset_obj_track_times(list.getId(), false);
  return list;
}

H5::Group MakeGroup(H5::Group& parent, const std::string& name) {
  const hid_t list = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(list, false);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, list, H5P_DEFAULT);
  H5Pclose(list);
  if (id < 0) throw H5::GroupIException("MakeGroup", "cannot create group " + name);
  H5Gclose(id);
  return parent.openGroup(name);
}

void Describe(H5::DataSet& set, const std::string& units, const std::string& description) {
  StringAttribute(set, "units", units);
  StringAttribute(set, "description", description);
}

template <class T>
const H5::PredType& Native() {
  if constexpr (std::is_same_v<T, double>) return H5::PredType::NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, int64_t>) return H5::PredType::NATIVE_INT64;
  if constexpr (std::is_same_v<T, uint64_t>) return H5::PredType::NATIVE_UINT64;
}

template <class T>
void Dataset(H5::Group& group, const std::string& name, const std::vector<T>& values,
             const std::string& units, const std::string& description) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSet set = group.createDataSet(name, Native<T>(), H5::DataSpace(1, dims), Untimed());
  if (!values.empty()) set.write(values.data(), Native<T>());
  Describe(set, units, description);
}

void StringDataset(H5::Group& group, const std::string& name,
                   const std::vector<std::string>& values, const std::string& description) {
  const hsize_t dims[1] = {values.size()};
  const H5::StrType type = VarString();
  H5::DataSet set = group.createDataSet(name, type, H5::DataSpace(1, dims), Untimed());
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  if (!values.empty()) set.write(pointers.data(), type);
  Describe(set, "", description);
}

// [rows x columns], rows padded with NaN to the longest.
void Matrix(H5::Group& group, const std::string& name, const std::vector<std::vector<double>>& rows,
            const std::string& units, const std::string& description) {
  size_t columns = 0;
  for (const auto& row : rows) columns = std::max(columns, row.size());
  std::vector<double> values(rows.size() * columns, kNaN);
  for (size_t r = 0; r < rows.size(); ++r)
    std::copy(rows[r].begin(), rows[r].end(), &values[r * columns]);
  const hsize_t dims[2] = {rows.size(), columns};
  H5::DataSet set =
      group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims), Untimed());
  if (!values.empty()) set.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  Describe(set, units, description);
}

void WriteBinned(H5::Group& group, const BinnedEnsemble& binned) {
  Dataset(group, "x_begin_m", binned.x_begin, "m", "travel where the bin begins");
  Dataset(group, "x_end_m", binned.x_end, "m", "travel where the bin ends");
  for (int q = 0; q < kEnsembleQuantities; ++q) {
    const EnsembleQuantityInfo& info = QuantityInfo(q);
    std::vector<double> mean, se;
    std::vector<int64_t> n;
    for (const BinStats& s : binned.stats[q]) {
      mean.push_back(s.mean);
      se.push_back(s.se);
      n.push_back(s.n);
    }
    const std::string stem = info.name;
    Dataset(group, stem + "_mean", mean, info.units,
            std::string("mean over runs of the runs' bin means: ") + info.description);
    Dataset(group, stem + "_se", se, info.units, "standard error of " + stem + "_mean");
    Dataset(group, stem + "_n", n, "1", "runs with a value of " + stem + " in the bin");
  }
}

void WriteRuns(H5::Group& group, const std::vector<RunRecord>& records) {
  std::vector<int64_t> cases, grains, steps;
  std::vector<uint64_t> seeds;
  std::vector<std::string> paths, status, messages, hashes;
  std::vector<double> wall, whole_drag, whole_lift, phi_d;
  std::vector<std::vector<double>> window_drag, window_lift;
  for (const RunRecord& r : records) {
    cases.push_back(r.case_index);
    seeds.push_back(r.seed);
    paths.push_back(r.path);
    status.push_back(r.status);
    messages.push_back(r.message);
    hashes.push_back(r.scene_hash);
    grains.push_back(r.grain_count);
    steps.push_back(r.steps);
    wall.push_back(r.wall_time);
    whole_drag.push_back(r.whole_drag);
    whole_lift.push_back(r.whole_lift);
    phi_d.push_back(r.phi_d);
    window_drag.push_back(r.window_drag);
    window_lift.push_back(r.window_lift);
  }
  Dataset(group, "case", cases, "1", "the run's case (/cases/case-NNN)");
  Dataset(group, "seed", seeds, "1", "the run's seed");
  StringDataset(group, "path", paths, "the run's folder, in the study folder");
  StringDataset(group, "status", status,
                "complete, unstable, interrupted, failed, unfinished, stale or missing");
  StringDataset(group, "message", messages, "why the run stopped, when it did");
  StringDataset(group, "scene_hash", hashes, "FNV-1a 64 of the run's scene.toml");
  Dataset(group, "grain_count", grains, "1", "grains in the run (summary.json)");
  Dataset(group, "steps", steps, "1", "integration steps of the run (summary.json)");
  Dataset(group, "wall_time_s", wall, "s",
          "the run's wall time (summary.json); the one number here that depends on the machine");
  Dataset(group, "whole_drag_N_per_m", whole_drag, "N/m", "mean drag over the whole travel");
  Dataset(group, "whole_lift_N_per_m", whole_lift, "N/m", "mean lift over the whole travel");
  Matrix(group, "window_drag_N_per_m", window_drag, "N/m",
         "mean drag per travel window (summary.json), [run x window], NaN-padded");
  Matrix(group, "window_lift_N_per_m", window_lift, "N/m",
         "mean lift per travel window (summary.json), [run x window], NaN-padded");
  Dataset(group, "phi_d_deg", phi_d, "degrees",
          "dynamic friction angle fitted to the run's force (analysis.fit); NaN without one");
}

}  // namespace

void WriteStudyH5(const std::string& path, const StudyIndex& index, const std::string& study_text,
                  const StudyEnsemble& ensemble) {
  H5::Exception::dontPrint();
  const StudyPlan& plan = index.plan;
  try {
    H5::FileAccPropList access;
    H5Pset_file_locking(access.getId(), false, true);  // as run.h5 (app/run_file.cc)
    H5::H5File file(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    H5::Group root = file.openGroup("/");
    StringAttribute(root, "format", kFormat);
    StringAttribute(root, "study", plan.name);
    StringAttribute(root, "study_hash", plan.study_hash);
    StringAttribute(root, "version", index.version);
    StringAttribute(root, "base_scene", index.base_scene);
    StringAttribute(root, "study_text", study_text);
    DoubleAttribute(root, "bin_width_m", plan.bin_width);
    StringAttribute(root, "binnings", kBinningsText);
    StringAttribute(root, "method", kMethod);
    StringAttribute(root, "sign_convention", kSignConvention);
    Dataset(root, "seeds", plan.seeds, "1", "the study's seeds, in its order");
    StringDataset(root, "axes", plan.axes, "the scene keys the study varies");

    H5::Group cases = MakeGroup(root, "cases");
    for (const CaseEnsemble& e : ensemble.cases) {
      const StudyCase& c = plan.cases[e.case_index];
      H5::Group group = MakeGroup(cases, c.dir);
      Int64Attribute(group, "index", c.index);
      StringAttribute(group, "label", c.label);
      StringAttribute(group, "dir", "runs/" + c.dir);
      for (size_t a = 0; a < plan.axes.size(); ++a)
        ValueAttribute(group, plan.axes[a], c.values[a]);
      DoubleAttribute(group, "travel_m", c.travel);
      Int64Attribute(group, "windows", c.windows);
      Int64Attribute(group, "curve_bins", static_cast<int64_t>(e.binned[0].x_begin.size()));
      Int64Attribute(group, "run_count", static_cast<int64_t>(e.runs.size()));
      Int64Attribute(group, "runs_complete", e.complete);
      DoubleAttribute(group, "phi_d_mean_deg", e.phi_d.mean);
      DoubleAttribute(group, "phi_d_se_deg", e.phi_d.se);
      Int64Attribute(group, "phi_d_n", e.phi_d.n);
      std::vector<int64_t> rows(e.runs.begin(), e.runs.end());
      Dataset(group, "runs", rows, "1", "rows of /runs holding this case's runs, in seed order");
      for (int b = 0; b < kBinnings; ++b) {
        H5::Group binned = MakeGroup(group, kBinningNames[b]);
        WriteBinned(binned, e.binned[b]);
      }
    }
    H5::Group runs = MakeGroup(root, "runs");
    WriteRuns(runs, ensemble.records);
    file.close();
  } catch (const H5::Exception& e) {
    throw IoError(path + ": cannot write the study ensemble: " + e.getDetailMsg());
  }
}

}  // namespace furrow
