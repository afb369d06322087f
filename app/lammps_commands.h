// The LAMMPS bridge on the command line:
//   furrow export-lammps SCENE -o DIR   the scene and its prepared bed as a LAMMPS deck
//   furrow import-lammps DIR -o RUN_DIR the LAMMPS run of such a deck as a furrow run folder
// (app/lammps_deck.h builds the deck, app/lammps_import.h parses what LAMMPS wrote; this file
// does the writing, with furrow's own writers).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace furrow {

struct ExportLammpsOptions {
  std::string scene_path;
  std::string out_dir;
  std::vector<std::string> overrides;  // --set key=value
  std::optional<uint64_t> seed;
  double disc_spacing = 0.0;  // m; 0 = plate.thickness / 4
  bool quiet = false;
};
int ExportLammpsCommand(const ExportLammpsOptions& options);

struct ImportLammpsOptions {
  std::string lammps_dir;
  std::string out_dir;
  bool quiet = false;
};
int ImportLammpsCommand(const ImportLammpsOptions& options);

}  // namespace furrow
