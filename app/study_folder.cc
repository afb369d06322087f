#include "app/study_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/run_file.h"  // IoError
#include "app/summary_json.h"
#include "app/text_file.h"
#include "engine/fnv1a.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIndexFormat = "furrow study folder 1";

std::string Hex(uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r')) {
    text.pop_back();
  }
  return text;
}

}  // namespace

std::optional<std::string> ReadWholeFile(const std::string& path) {
  // A study's records are small; a device or a huge file put in their place is not one.
  constexpr int64_t kLargestRecord = int64_t(1) << 28;  // 256 MB
  std::string text;
  if (!ReadBoundedFile(path, kLargestRecord, "study record", &text).empty()) return std::nullopt;
  return text;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (!file) throw IoError(path + ": cannot write: " + std::strerror(errno));
  bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  ok = std::fflush(file) == 0 && ok;
  const int saved_errno = errno;
  ok = std::fclose(file) == 0 && ok;
  if (!ok || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw IoError(path + ": cannot write: " + std::strerror(ok ? errno : saved_errno));
  }
}

StudyIndex MakeStudyIndex(const StudyPlan& plan, Shard shard, const StudySpec& spec) {
  StudyIndex index;
  index.plan = plan;
  for (StudyRun& run : index.plan.runs) {
    run.scene_text.clear();
    run.bed_key.clear();
    run.bed_path.clear();
  }
  index.shard = shard;
  index.base_scene = spec.scene;
  index.version = FURROW_VERSION;
  return index;
}

void WriteStudyIndex(const std::string& folder, const StudyIndex& index) {
  const StudyPlan& plan = index.plan;
  nlohmann::json cases = nlohmann::json::array();
  for (const StudyCase& c : plan.cases) {
    cases.push_back({{"index", c.index},
                     {"dir", c.dir},
                     {"label", c.label},
                     {"values", c.values},
                     {"travel_m", c.travel},
                     {"windows", c.windows},
                     {"plate_angle_rad", c.angle}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const StudyRun& r : plan.runs) {
    runs.push_back(
        {{"case", r.case_index}, {"seed", r.seed}, {"path", r.path}, {"scene_hash", r.scene_hash}});
  }
  const auto [begin, end] = ShardRange(plan.runs.size(), index.shard);
  const nlohmann::json document = {
      {"format", kIndexFormat},
      {"study", plan.name},
      {"study_hash", plan.study_hash},
      {"version", index.version},
      {"base_scene", index.base_scene},
      {"bin_width_m", plan.bin_width},
      {"axes", plan.axes},
      {"seeds", plan.seeds},
      {"cases", cases},
      {"runs", runs},
      {"shard",
       {{"index", index.shard.index},
        {"count", index.shard.count},
        {"first_run", begin},
        {"end_run", end},
        {"rule",
         "runs in the canonical order (seed, then case) cut into count contiguous blocks; "
         "block K holds runs floor(K R / count) to floor((K + 1) R / count) - 1"}}},
  };
  WriteJsonAtomically((fs::path(folder) / kStudyIndexName).string(), document);
}

StudyIndex ReadStudyIndex(const std::string& folder) {
  const std::string path = (fs::path(folder) / kStudyIndexName).string();
  const std::optional<std::string> text = ReadWholeFile(path);
  if (!text) throw IoError(path + ": cannot read: " + std::strerror(errno));
  StudyIndex index;
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    if (j.at("format") != kIndexFormat) {
      throw IoError(path + ": format '" + j.at("format").get<std::string>() + "', expected '" +
                    kIndexFormat + "'");
    }
    StudyPlan& plan = index.plan;
    plan.name = j.at("study");
    plan.study_hash = j.at("study_hash");
    plan.bin_width = j.at("bin_width_m");
    plan.axes = j.at("axes").get<std::vector<std::string>>();
    plan.seeds = j.at("seeds").get<std::vector<uint64_t>>();
    index.version = j.at("version");
    index.base_scene = j.at("base_scene");
    for (const nlohmann::json& c : j.at("cases")) {
      StudyCase out;
      out.index = c.at("index");
      out.dir = c.at("dir");
      out.label = c.at("label");
      out.values = c.at("values").get<std::vector<std::string>>();
      out.travel = c.at("travel_m");
      out.windows = c.at("windows");
      out.angle = c.at("plate_angle_rad");
      if (out.index != static_cast<int>(plan.cases.size()))
        throw IoError(path + ": cases out of order");
      plan.cases.push_back(std::move(out));
    }
    for (const nlohmann::json& r : j.at("runs")) {
      StudyRun out;
      out.case_index = r.at("case");
      out.seed = r.at("seed");
      out.path = r.at("path");
      out.scene_hash = r.at("scene_hash");
      if (out.case_index < 0 || out.case_index >= static_cast<int>(plan.cases.size()) ||
          out.path.find("..") != std::string::npos || out.path.rfind("runs/", 0) != 0) {
        throw IoError(path + ": run " + out.path + " is not a run of this study's folder");
      }
      plan.runs.push_back(std::move(out));
    }
    index.shard.index = j.at("shard").at("index");
    index.shard.count = j.at("shard").at("count");
    if (index.shard.count < 1 || index.shard.index < 0 || index.shard.index >= index.shard.count) {
      throw IoError(path + ": bad shard");
    }
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path + ": not a study index: " + e.what());
  }
  return index;
}

std::optional<StudyIndex> ExistingStudy(const std::string& folder, std::string* error) {
  error->clear();
  std::error_code ec;
  if (!fs::exists(folder, ec)) return std::nullopt;
  if (!fs::is_directory(folder, ec)) {
    *error = folder + " exists and is not a folder";
    return std::nullopt;
  }
  // Empty, or holding only the lock of a study that stopped before it wrote anything.
  bool empty = true;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().filename() != ".lock") empty = false;
  }
  if (empty) return std::nullopt;
  if (!fs::exists(fs::path(folder) / kStudyIndexName, ec)) {
    *error = folder + " is not empty and holds no study (no " + kStudyIndexName + ")";
    return std::nullopt;
  }
  try {
    return ReadStudyIndex(folder);
  } catch (const IoError& e) {
    *error = e.what();
    return std::nullopt;
  }
}

StudyFolderLock::StudyFolderLock(const std::string& folder) {
  std::error_code error;
  fs::create_directories(folder, error);
  const int fd = ::open((fs::path(folder) / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return;
  }
  fd_ = fd;
}

StudyFolderLock::~StudyFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

bool StoredRunStatus::finished() const {
  return status == "complete" || status == "unstable" || status == "failed";
}

StoredRunStatus ReadRunStatus(const std::string& run_dir, const std::string& scene_hash) {
  std::error_code error;
  if (!fs::is_directory(run_dir, error)) return {"missing", ""};
  const std::optional<std::string> scene =
      ReadWholeFile((fs::path(run_dir) / kRunSceneName).string());
  if (!scene || Hex(Fnv1a64(*scene)) != scene_hash) {
    return {"stale", "its scene.toml is not the study's scene for this run"};
  }
  nlohmann::json summary;
  if (const auto text = ReadWholeFile((fs::path(run_dir) / "summary.json").string())) {
    try {
      summary = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception&) {
      summary = nullptr;
    }
  }
  const std::string state =
      summary.is_object() ? summary.value("/status/state"_json_pointer, "") : std::string();
  const std::string message =
      summary.is_object() ? summary.value("/status/message"_json_pointer, "") : std::string();
  if (state == "complete") {
    const auto hash = ReadWholeFile((fs::path(run_dir) / kRunHashName).string());
    if (hash && Trimmed(*hash) == scene_hash) return {"complete", ""};
    return {"unfinished", "summary.json says complete but run.hash was never written"};
  }
  if (!state.empty()) return {state, message};
  const std::string last = LastLogLine(run_dir);
  if (!last.empty()) return {"failed", last};
  return {"unfinished", ""};
}

void MarkRunComplete(const std::string& run_dir, const std::string& scene_hash) {
  WriteFileAtomically((fs::path(run_dir) / kRunHashName).string(), scene_hash + "\n");
}

std::string LastLogLine(const std::string& run_dir) {
  return LastLineOf((fs::path(run_dir) / kRunLogName).string());
}

std::string LastLineOf(const std::string& path) {
  const std::optional<std::string> log = ReadWholeFile(path);
  if (!log) return "";
  std::istringstream lines(*log);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (!Trimmed(line).empty()) last = Trimmed(line);
  }
  return last;
}

}  // namespace furrow
