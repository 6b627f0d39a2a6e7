// "Did you mean": the candidate nearest a misspelt word, for error messages
// (scene keys, --set keys, scene names, subcommands).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

// Levenshtein distance: insertions, deletions and substitutions.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate `word` most likely misspells: within an edit distance of 1
// (2 for words longer than 5 letters), or one that extends it with `_...`
// (`angle` for `angle_deg`). None when nothing is that close.
std::optional<std::string> closest_word(const std::string& word,
                                        const std::vector<std::string>& candidates);

// " (did you mean 'x'?)", or "" when closest_word finds nothing.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace formsim
