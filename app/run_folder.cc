#include "app/run_folder.h"

#include <filesystem>
#include <system_error>

#include "app/run_file.h"
#include "engine/errors.h"

namespace furrow {

namespace {

namespace fs = std::filesystem;

constexpr size_t kLongestName = 100;

// What marks a folder as a run's, and what else a run or a render writes there.
constexpr const char* kRunFiles[] = {"run.h5", "forces.csv", "summary.json", "frames", "video.mp4"};
constexpr const char* kMoreRunFiles[] = {"fig8_inertial_number.png", "fig10a_pile_height.png",
                                         "fig10b_total_force.png", "render", ".furrow-reserve"};

bool Kept(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '-' || c == '_' || c == '+' || c >= 0x80;
}

}  // namespace

std::string SafeFileName(const std::string& name) {
  std::string out;
  for (char c : name) out += Kept(static_cast<unsigned char>(c)) ? c : '_';
  if (!out.empty() && out[0] == '.') out[0] = '_';  // no ".", "..", nor a hidden folder
  if (out.size() > kLongestName) {
    out.resize(kLongestName);
    // Not in the middle of a UTF-8 character: drop its continuation bytes and its lead.
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
  }
  return out.empty() ? "unnamed" : out;
}

bool HoldsRun(const std::string& dir) {
  std::error_code ignored;
  for (const char* name : kRunFiles) {
    if (fs::exists(fs::path(dir) / name, ignored)) return true;
  }
  return false;
}

void ClearRun(const std::string& dir) {
  const fs::path folder(dir);
  if (RunFileIsBeingWritten((folder / "run.h5").string())) {
    throw InputError(dir +
                     ": another furrow run is writing this folder; --force does not "
                     "replace a run while it runs");
  }
  std::error_code error;
  for (const auto* names : {&kRunFiles, &kMoreRunFiles}) {
    for (const char* name : *names) {
      fs::remove_all(folder / name, error);
      if (error) throw InputError(dir + "/" + name + ": cannot remove: " + error.message());
    }
  }
  // Temporary files of a run that was killed: .run.h5.tmp.*, summary.json.tmp.*.
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".run.h5.tmp.", 0) == 0 || name.rfind("summary.json.tmp.", 0) == 0) {
      fs::remove(entry.path(), error);
    }
  }
}

std::string PrepareRunFolder(const std::string& requested, const std::string& scene_name,
                             bool force, bool* created) {
  const std::string dir = requested.empty() ? "out/" + SafeFileName(scene_name) : requested;
  std::error_code error;
  *created = !fs::exists(dir, error);
  if (!*created && HoldsRun(dir)) {
    if (!force) {
      throw InputError(dir +
                       " holds a run already (run.h5, forces.csv, summary.json, frames/ or "
                       "video.mp4); give another -o, or --force to replace it (what furrow "
                       "wrote there is removed first)");
    }
    ClearRun(dir);
  }
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir, error)) {
    throw InputError("cannot create the output folder " + dir + ": " +
                     (error ? error.message() : "it exists and is not a folder"));
  }
  return dir;
}

}  // namespace furrow
