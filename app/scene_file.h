// Reading a scene file (TOML) into a validated Scene. The whole file is parsed, then the
// whole scene is validated, and every problem is reported at once, each at the line and
// column of the value (or key) at fault. The schema is in app/scene_schema.h, the user's
// reference in scenes/README.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/scene.h"

namespace furrow {

struct SceneIssue {
  std::string file;     // the scene file, or "--set" for a command-line override
  int line = 1;         // 1-based
  int column = 1;       // 1-based
  std::string key;      // dotted, e.g. "plate.angle"; "" when the whole file is at fault
  std::string message;  // what is wrong and what is allowed
  bool is_warning = false;

  // "file:line:column: key: message" ("file:line:column: message" when key is empty).
  std::string Format() const;
};

struct SceneLoad {
  std::optional<Scene> scene;  // set when there are no errors (warnings allowed)
  std::vector<SceneIssue> errors;
  std::vector<SceneIssue> warnings;
};

// The largest scene file read (a scene is a few kB; anything larger is not one).
inline constexpr int64_t kMaxSceneFileBytes = 1 << 20;

// Reads and validates the scene file at `path` (a regular file of at most
// kMaxSceneFileBytes). `overrides` are "key=value" strings
// from --set on the command line (e.g. "plate.angle=45", "render.enabled=true",
// "analysis.fields=[\"inertial_number\"]"): the value is TOML, a bare word is taken as a
// string; each is applied over the file's table before validation.
SceneLoad LoadSceneFile(const std::string& path, const std::vector<std::string>& overrides = {});

// The same for text in memory; `source_name` names it in messages and in source_path.
SceneLoad ParseSceneText(const std::string& text, const std::string& source_name,
                         const std::vector<std::string>& overrides = {});

}  // namespace furrow
