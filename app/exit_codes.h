// Exit codes, the same for every subcommand (README, "Exit codes"):
//   0  done;
//   1  pictures differ from their golden ones beyond the tolerance (compare, render --golden);
//   2  bad input or an unusable path (engine/errors.h, InputError): nothing ran, nothing
//      was written;
//   3  a run or a replay stopped (unstable, interrupted, a write or read that failed
//      part-way): what was written so far is readable.
#pragma once

namespace furrow {

inline constexpr int kExitOk = 0;
inline constexpr int kExitDiffers = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitStopped = 3;

}  // namespace furrow
