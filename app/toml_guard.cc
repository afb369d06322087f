#include "app/toml_guard.h"

namespace furrow {

std::optional<TextPosition> NonAsciiOutsideStrings(std::string_view text) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  In in = In::kCode;
  TextPosition at;
  const auto starts = [&](size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  // A byte-order mark at the start is no character of the file's (toml++ skips it).
  const size_t first = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  for (size_t i = first; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t skip = [&]() -> size_t {
      switch (in) {
        case In::kCode:
          if (c >= 0x80) return SIZE_MAX;  // refused
          if (c == '#') in = In::kComment;
          if (starts(i, "\"\"\"")) return in = In::kMultiBasic, 2;
          if (starts(i, "'''")) return in = In::kMultiLiteral, 2;
          if (c == '"') in = In::kBasic;
          if (c == '\'') in = In::kLiteral;
          return 0;
        case In::kComment:
          if (c == '\n') in = In::kCode;
          return 0;
        case In::kBasic:
          if (c == '\\') return 1;  // the escaped character is the string's
          if (c == '"' || c == '\n') in = In::kCode;
          return 0;
        case In::kLiteral:
          if (c == '\'' || c == '\n') in = In::kCode;
          return 0;
        case In::kMultiBasic:
          if (c == '\\') return 1;
          if (starts(i, "\"\"\"")) return in = In::kCode, 2;
          return 0;
        case In::kMultiLiteral:
          if (starts(i, "'''")) return in = In::kCode, 2;
          return 0;
      }
      return 0;
    }();
    if (skip == SIZE_MAX) return at;
    // Lines and columns of the characters passed over, the skipped ones included.
    for (size_t k = i; k <= i + skip && k < text.size(); ++k) {
      const unsigned char b = static_cast<unsigned char>(text[k]);
      if (b == '\n') {
        ++at.line;
        at.column = 1;
      } else if ((b & 0xC0) != 0x80) {
        ++at.column;  // a UTF-8 continuation byte is part of its character's column
      }
    }
    i += skip;
  }
  return std::nullopt;
}

}  // namespace furrow
