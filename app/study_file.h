// Reading a study file (TOML): a base scene, values set on every run, the axes to vary and
// the seeds. The whole file is parsed and checked, and every problem is reported at once as
// `file:line:column: key: what is wrong; what is allowed`, as for scenes. The values themselves
// are checked later, by the scene parser, on every generated scene (app/study_plan.h). The
// format's reference is scenes/studies/README.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/scene_file.h"  // SceneIssue

namespace furrow {

inline constexpr double kDefaultStudyBinWidth = 0.002;  // m of travel

// A scene value in the study file: its TOML text (as the user wrote it where that is one
// clean line, else as toml++ prints it) and where it stands.
struct StudyValue {
  std::string text;  // e.g. "30", "0.1", "[1920, 1080]", "\"lucy\""
  int line = 1;      // 1-based, in the study file
  int column = 1;
  bool as_written = false;  // text is the file's own, so columns inside it match the file's
};

// A scene key given in [set], with its value.
struct StudySetting {
  std::string key;  // dotted scene key: "plate.travel", "threads"
  StudyValue value;
};

// A scene key given in [axes], with the values it takes.
struct StudyAxis {
  std::string key;  // dotted scene key: "plate.angle"
  int line = 1;     // of the key
  int column = 1;
  std::vector<StudyValue> values;  // at least one, no two equal
};

struct StudySpec {
  std::string path;               // the study file as given
  std::string text;               // its bytes
  std::string name;               // letters, digits, '.', '_', '-'
  std::string scene;              // the base scene as written, relative to the study file's folder
  std::string scene_path;         // the base scene's path: the study file's folder / scene
  std::string scene_text;         // the base scene's bytes
  std::vector<uint64_t> seeds;    // in the file's order, distinct
  std::vector<StudySetting> set;  // in the file's order
  std::vector<StudyAxis> axes;    // in the file's order: the first varies slowest
  double bin_width = kDefaultStudyBinWidth;  // m of travel, for the ensemble's curves
};

struct StudyLoad {
  std::optional<StudySpec> spec;  // set when there are no errors
  std::vector<SceneIssue> errors;
};

// Reads and checks the study file at `path`, and reads its base scene's text.
StudyLoad LoadStudyFile(const std::string& path);

// The same for text in memory; `path` names it in messages and locates the base scene.
StudyLoad ParseStudyText(const std::string& text, const std::string& path);

}  // namespace furrow
