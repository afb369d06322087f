// `furrow merge DIR... -o OUT`: joins the folders of a study's shards (or of any runs of one
// study) into one study folder and writes its ensemble. The folders must hold the same study
// (the same study hash: study file, base scene and furrow version); each run is copied from
// the first folder, in the order given, that holds it complete (else the first that holds it
// failed). The ensemble is computed from OUT's runs in the canonical order, so it equals the
// unsharded study's bit for bit.
#pragma once

#include <string>
#include <vector>

namespace furrow {

struct MergeOptions {
  std::vector<std::string> folders;
  std::string out_dir;
  bool quiet = false;  // no closing summary
};

// Exit codes: 0 every run complete and the ensemble written; 2 a folder is not a study, the
// folders hold different studies, or OUT holds another study (nothing was written); 3 some
// runs are missing, unfinished or failed (missing or unfinished: no ensemble), or a copy or
// the ensemble failed.
int MergeCommand(const MergeOptions& options);

}  // namespace furrow
