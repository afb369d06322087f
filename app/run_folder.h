// The folder a run writes (README, "Commands"): -o DIR, or out/<scene name> with the name
// made safe for a path. A folder that holds a run already is refused unless --force,
// which first clears what furrow wrote there (and nothing else).
#pragma once

#include <string>

namespace furrow {

// `name` as one path component: letters, digits, '.', '-', '_', '+' and UTF-8 kept, any
// other byte ('/', control characters, spaces) an '_', no leading '.', at most 100 bytes;
// "unnamed" when nothing is left.
std::string SafeFileName(const std::string& name);

// True when `dir` holds any of the files a run writes (run.h5, forces.csv, summary.json,
// frames/, video.mp4).
bool HoldsRun(const std::string& dir);

// Removes what a run or a render wrote in `dir`: run.h5, forces.csv, summary.json,
// frames/, video.mp4, the figures, render/ and the temporary files of an interrupted run.
// Throws InputError when another process is writing the folder's run.h5.
void ClearRun(const std::string& dir);

// The run's folder, created: `requested` or out/<SafeFileName(scene_name)>. Throws
// InputError when it cannot be made, or when it holds a run and `force` is false.
// *created tells whether this call made the folder (to remove it again when nothing was
// run).
std::string PrepareRunFolder(const std::string& requested, const std::string& scene_name,
                             bool force, bool* created);

}  // namespace furrow
