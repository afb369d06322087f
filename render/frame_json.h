// A Frame as JSON, so that a frame can be stored (tests/data/sim_frame.json), inspected and
// rendered again without the engine. Format: see frame_json.cc (keys mirror frame.h).
#pragma once

#include <string>

#include "render/frame.h"

namespace furrow {

// Parses JSON text into *frame. "" or a message naming the key that is wrong.
std::string FrameFromJson(const std::string& text, Frame* frame);
std::string ReadFrameJson(const std::string& path, Frame* frame);

// NaN values are written as null. Doubles keep 9 significant digits (sub-micrometre in metres).
std::string FrameToJson(const Frame& frame);
std::string WriteFrameJson(const Frame& frame, const std::string& path);

}  // namespace furrow
