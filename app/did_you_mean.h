// "Did you mean ...?" hints for misspelt names (scene keys, tables, choices).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace furrow {

// Optimal string alignment distance: insertions, deletions, substitutions and
// transpositions of neighbours each cost 1 ("angel" -> "angle" is 1, not 2), ASCII
// case ignored.
int EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `word`, if it is close enough to be a plausible typo:
// at most max(1, (|word| + 2) / 3) edits, ties broken by the candidates' order.
std::optional<std::string> DidYouMean(std::string_view word,
                                      const std::vector<std::string>& candidates);

}  // namespace furrow
