#include "app/travel_spans.h"

#include <algorithm>
#include <cmath>

#include "app/did_you_mean.h"

namespace furrow {

namespace {

std::string NodeText(const toml::node& node) {
  if (node.is_number()) return FormatNumber(*node.value<double>());
  if (node.is_string()) {
    // Piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.
    std::string quoted = "\"";
    quoted += *node.value<std::string_view>();
    quoted += '"';
    return quoted;
  }
  if (node.is_boolean()) return *node.value<bool>() ? "true" : "false";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "the value";
}

}  // namespace

std::optional<std::vector<TravelSpan>> ReadTravelSpans(const KeySpec& spec, const toml::node& node,
                                                       std::vector<SpanIssue>* issues) {
  const std::string payload(spec.span_key);
  const bool text = payload == "text";
  auto issue = [&](const toml::source_region& where, std::string message) {
    issues->push_back({where, std::move(message)});
  };
  const toml::array* array = node.as_array();
  if (!array) {
    issue(node.source(), "expected " + ExpectedType(spec) + " in [ ], got " + NodeText(node));
    return std::nullopt;
  }
  const std::vector<std::string> keys = {"from", "to", payload};
  std::vector<TravelSpan> spans;
  bool ok = true;
  for (size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const std::string which = "element " + std::to_string(i + 1);
    const toml::table* table = element.as_table();
    if (!table) {
      issue(element.source(),
            which + " is " + NodeText(element) + "; expected " + ExpectedType(spec));
      ok = false;
      continue;
    }
    bool good = true;
    for (auto&& [key, value] : *table) {
      const std::string name(key.str());
      if (std::find(keys.begin(), keys.end(), name) != keys.end()) continue;
      const std::optional<std::string> hint = DidYouMean(name, keys);
      issue(key.source(), which + ": unknown key '" + name + "'" +
                              (hint ? "; did you mean '" + *hint + "'?" : "") +
                              " allowed keys: from, to, " + payload);
      good = false;
    }
    TravelSpan span;
    for (const char* bound : {"from", "to"}) {
      const toml::node* v = table->get(bound);
      const bool number = v && v->is_number();
      const double x = number ? *v->value<double>() : NAN;
      if (!v) {
        issue(element.source(), which + ": " + bound + " is missing; give it in m of travel");
        good = false;
      } else if (!number || !std::isfinite(x) || x < 0.0) {
        issue(v->source(),
              which + ": " + bound + " must be a number >= 0 (m of travel), got " + NodeText(*v));
        good = false;
      }
      (std::string(bound) == "from" ? span.from : span.to) = x;
    }
    if (good && !(span.from < span.to)) {
      issue(element.source(), which + ": from = " + FormatNumber(span.from) +
                                  " must be below to = " + FormatNumber(span.to));
      good = false;
    }
    const toml::node* v = table->get(payload);
    if (!v) {
      issue(element.source(), which + ": " + payload + " is missing");
      good = false;
    } else if (text) {
      if (!v->is_string() || v->value<std::string_view>()->empty()) {
        issue(v->source(), which + ": text must be a non-empty string, got " + NodeText(*v));
        good = false;
      } else {
        span.text = std::string(*v->value<std::string_view>());
      }
    } else if (!v->is_number() || !std::isfinite(*v->value<double>()) ||
               !spec.range.Contains(*v->value<double>())) {
      issue(v->source(), which + ": " + payload + " " + NodeText(*v) +
                             " is not allowed; allowed: " + spec.range.Describe(payload, ""));
      good = false;
    } else {
      span.value = *v->value<double>();
    }
    if (good && !text) {
      for (const TravelSpan& other : spans) {
        if (span.from < other.to && other.from < span.to) {
          issue(element.source(), which + ": [" + FormatNumber(span.from) + ", " +
                                      FormatNumber(span.to) + ") overlaps [" +
                                      FormatNumber(other.from) + ", " + FormatNumber(other.to) +
                                      "); give each travel one " + payload);
          good = false;
          break;
        }
      }
    }
    if (good) spans.push_back(span);
    ok = ok && good;
  }
  if (!ok) return std::nullopt;
  return spans;
}

}  // namespace furrow
