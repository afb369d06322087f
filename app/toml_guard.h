// What the TOML parser must not be given. toml++ 3.3 (Debian 12) reaches an "unreachable"
// point, undefined behaviour, when it asks whether some non-ASCII characters are
// whitespace (U+00A1 .. U+0499, U+2C4E .. U+3047 and U+FE4E .. U+FEFE among others; found
// by make fuzz). It asks that only outside strings and comments, where TOML 1.0 allows no
// non-ASCII character at all: such text is refused here, as the syntax error it is, before
// toml++ sees it.
#pragma once

#include <optional>
#include <string_view>

namespace furrow {

struct TextPosition {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in characters (UTF-8 sequences), as toml++ counts them
};

// The first non-ASCII character outside a string or a comment, if any.
std::optional<TextPosition> NonAsciiOutsideStrings(std::string_view text);

}  // namespace furrow
