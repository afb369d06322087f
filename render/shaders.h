// The renderer's four GLSL 330 programs (render/README.md, "Platform notes": analytic
// coverage in the fragment shaders, since MSAA does not smooth discard-masked shapes).
// Every position reaches them in pixels (origin top-left, y down).
#pragma once

#include <GL/gl.h>

#include <string>

namespace furrow {

enum class ShaderProgram {
  kTriangles,  // per-vertex colour, coverage across a line's width
  kDisks,      // instanced disks with an outline ring
  kArrows,     // instanced arrows: a shaft and a triangular head
  kTextured,   // glyph coverage, RGBA images, premultiplied RGBA images
};

// Compiles and links one program in the current context: its id, or 0 and *error.
GLuint BuildProgram(ShaderProgram which, std::string* error);

}  // namespace furrow
