// The scene schema said to people (app/scene_schema.h): numbers as written, each key's
// type, default and allowed values, the Markdown reference of scenes/README.md, and a
// scene's settings as text (run.h5's /meta, the study's records). The table itself is in
// scene_schema.cc.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "app/scene_schema.h"

namespace furrow {

namespace {

std::string Join(const std::vector<std::string_view>& items, std::string_view separator,
                 std::string_view quote = "") {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += quote;
    out += items[i];
    out += quote;
  }
  return out;
}

std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

// Spans as TOML: [{from = 0, to = 0.01, text = "..."}, ...].
std::string TravelSpansText(const std::vector<TravelSpan>& spans, std::string_view span_key) {
  std::string out = "[";
  for (size_t i = 0; i < spans.size(); ++i) {
    const TravelSpan& s = spans[i];
    out += (i ? ", " : "") + std::string("{from = ") + FormatNumber(s.from) +
           ", to = " + FormatNumber(s.to) + ", " + std::string(span_key) + " = ";
    out += span_key == "text" ? Quoted(s.text) : FormatNumber(s.value);
    out += "}";
  }
  return out + "]";
}

// Type column of the reference.
std::string TypeName(const KeySpec& key) {
  return std::visit(
      [&](auto field) -> std::string {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, DoubleField>) return "number";
        if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
          return "integer";
        }
        if constexpr (std::is_same_v<F, BoolField>) return "boolean";
        if constexpr (std::is_same_v<F, StringField>) return "string";
        if constexpr (std::is_same_v<F, StringListField>) return "array of strings";
        if constexpr (std::is_same_v<F, IntPairField>) {
          return "[" + std::string(key.pair_names) + "] integers";
        }
        if constexpr (std::is_same_v<F, TravelSpanListField>) {
          return "array of {from, to, " + std::string(key.span_key) + "}";
        }
      },
      key.field);
}

// The default a default-built Scene holds, as it would be written in a file.
std::string DefaultText(const KeySpec& key) {
  if (key.required) return "required";
  std::string text;
  if (!key.default_text.empty()) {
    text = key.default_text;
  } else {
    Scene scene;
    text = std::visit(
        [&](auto field) -> std::string {
          using F = decltype(field);
          if constexpr (std::is_same_v<F, DoubleField>) {
            // Scaled defaults (radians) carry round-off: six digits give "60", not 59.99...
            return key.scale == 1.0 ? FormatNumber(field(scene))
                                    : FormatNumber(field(scene) / key.scale, 6);
          }
          if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
            return std::to_string(field(scene));
          }
          if constexpr (std::is_same_v<F, BoolField>) return field(scene) ? "true" : "false";
          if constexpr (std::is_same_v<F, StringField>) return Quoted(field(scene));
          if constexpr (std::is_same_v<F, StringListField>) {
            std::vector<std::string_view> items(field(scene).begin(), field(scene).end());
            return "[" + Join(items, ", ", "\"") + "]";
          }
          if constexpr (std::is_same_v<F, IntPairField>) {
            auto [a, b] = field(scene);
            return "[" + std::to_string(*a) + ", " + std::to_string(*b) + "]";
          }
          if constexpr (std::is_same_v<F, TravelSpanListField>) {
            return field(scene).empty() ? "[]" : TravelSpansText(field(scene), key.span_key);
          }
        },
        key.field);
    text = "`" + text + "`";
  }
  if (key.origin == DefaultFrom::kPaper) text += " (paper)";
  if (key.origin == DefaultFrom::kOurs) text += " (ours)";
  return text;
}

}  // namespace

std::string ValueRange::Describe(std::string_view name, std::string_view unit) const {
  std::string out;
  const std::string n(name);
  if (!std::isinf(min) && !std::isinf(max)) {
    out = FormatNumber(min) + (min_open ? " < " : " <= ") + n + (max_open ? " < " : " <= ") +
          FormatNumber(max);
  } else if (!std::isinf(min)) {
    out = n + (min_open ? " > " : " >= ") + FormatNumber(min);
  } else if (!std::isinf(max)) {
    out = n + (max_open ? " < " : " <= ") + FormatNumber(max);
  } else {
    out = "any " + n;
  }
  if (!unit.empty()) {
    out += ' ';
    out += unit;
  }
  return out;
}

std::string FormatNumber(double value, int significant) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  if (significant > 0) {
    const double magnitude = std::fabs(value);
    // Small and large numbers in scientific form, like a physicist writes them.
    const bool scientific = magnitude != 0.0 && (magnitude < 1e-2 || magnitude >= 1e6);
    std::snprintf(buffer, sizeof buffer, scientific ? "%.*e" : "%.*g",
                  scientific ? significant - 1 : significant, value);
  } else {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer - 1, value);
    *result.ptr = '\0';
  }
  std::string text(buffer);
  const size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string mantissa = text.substr(0, e);
  std::string exponent = text.substr(e + 1);
  const bool negative = !exponent.empty() && exponent[0] == '-';
  if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  // "%.2e" gives "2.00e-4": trailing zeros say nothing the digits before them do not.
  if (significant > 0 && mantissa.find('.') != std::string::npos) {
    while (mantissa.back() == '0') mantissa.pop_back();
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

std::string ExpectedType(const KeySpec& key) {
  return std::visit(
      [&](auto field) -> std::string {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, DoubleField>) {
          return key.unit.empty() ? "a number" : "a number (" + std::string(key.unit) + ")";
        }
        if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
          return "an integer";
        }
        if constexpr (std::is_same_v<F, BoolField>) return "a boolean (true or false)";
        if constexpr (std::is_same_v<F, StringField>) {
          return key.choices.empty() ? "a string" : "a string, one of: " + Join(key.choices, ", ");
        }
        if constexpr (std::is_same_v<F, StringListField>) return "an array of strings";
        if constexpr (std::is_same_v<F, IntPairField>) {
          return "an array of two integers [" + std::string(key.pair_names) + "]";
        }
        if constexpr (std::is_same_v<F, TravelSpanListField>) {
          return "an array of tables {from = m, to = m, " + std::string(key.span_key) + " = " +
                 (key.span_key == "text" ? "\"...\"" : "a number") + "}";
        }
      },
      key.field);
}

std::string DescribeAllowed(const KeySpec& key) {
  return std::visit(
      [&](auto field) -> std::string {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, DoubleField> || std::is_same_v<F, IntField> ||
                      std::is_same_v<F, Uint64Field>) {
          return key.range.Describe(key.name, key.unit);
        }
        if constexpr (std::is_same_v<F, BoolField>) return "true or false";
        if constexpr (std::is_same_v<F, StringField>) {
          if (!key.choices.empty()) return "one of: " + Join(key.choices, ", ");
          return key.required ? "any non-empty string" : "any string";
        }
        if constexpr (std::is_same_v<F, StringListField>) {
          return "each at most once of: " + Join(key.choices, ", ");
        }
        if constexpr (std::is_same_v<F, IntPairField>) {
          const std::string names(key.pair_names);
          const size_t comma = names.find(", ");
          const std::string first = names.substr(0, comma);
          const std::string second = names.substr(comma + 2);
          std::string out = key.range.Describe(first, "") + ", " + key.range2.Describe(second, "");
          if (!key.unit.empty()) {
            out += ' ';
            out += key.unit;
          }
          if (key.even) out += ", both even";
          return out;
        }
        if constexpr (std::is_same_v<F, TravelSpanListField>) {
          std::string out = "0 <= from < to";
          if (key.span_key == "text") return out + ", text not empty";
          return out + ", " + key.range.Describe(key.span_key, "") + ", spans not overlapping";
        }
      },
      key.field);
}

std::string SceneSchemaMarkdown() {
  std::ostringstream out;
  for (const TableSpec& table : SceneSchema()) {
    if (table.name.empty()) {
      out << "### Top level\n\n";
    } else {
      out << "### `[" << table.name << "]`\n\n";
    }
    out << "Keys of " << table.meaning << ".\n\n";
    out << "| key | type | unit | default | allowed | meaning | why this range |\n";
    out << "|---|---|---|---|---|---|---|\n";
    for (const KeySpec& key : table.keys) {
      out << "| `" << key.name << "` | " << TypeName(key) << " | "
          << (key.unit.empty() ? "-" : std::string(key.unit)) << " | " << DefaultText(key) << " | "
          << DescribeAllowed(key) << " | " << key.meaning << " | "
          << (key.range_reason.empty() ? "-" : std::string(key.range_reason)) << " |\n";
    }
    out << "\n";
  }
  std::string text = out.str();
  text.pop_back();  // one newline at the end, not a blank line
  return text;
}

std::vector<std::pair<std::string, SettingValue>> SceneSettings(const Scene& scene) {
  Scene copy = scene;  // the schema's accessors take a mutable Scene
  std::vector<std::pair<std::string, SettingValue>> out;
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      std::string name = table.name.empty() ? std::string(key.name)
                                            : std::string(table.name) + "." + std::string(key.name);
      SettingValue value = std::visit(
          [&](auto field) -> SettingValue {
            using F = decltype(field);
            if constexpr (std::is_same_v<F, DoubleField>) {
              return field(copy) / key.scale;
            } else if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, BoolField>) {
              return int64_t(field(copy));
            } else if constexpr (std::is_same_v<F, Uint64Field>) {
              return int64_t(field(copy));
            } else if constexpr (std::is_same_v<F, StringField>) {
              return field(copy);
            } else if constexpr (std::is_same_v<F, StringListField>) {
              std::string joined;
              for (const std::string& v : field(copy)) joined += (joined.empty() ? "" : ",") + v;
              return joined;
            } else if constexpr (std::is_same_v<F, TravelSpanListField>) {
              return TravelSpansText(field(copy), key.span_key);
            } else {
              const auto [a, b] = field(copy);
              return std::to_string(*a) + "," + std::to_string(*b);
            }
          },
          key.field);
      out.emplace_back(std::move(name), std::move(value));
    }
  }
  return out;
}

}  // namespace furrow
