#pragma once
// "Did you mean": the names closest to a mistyped one, for every place a name is parsed
// (kernels, lattices, functions, forms, formats, options). Close means an edit distance
// (insertions, deletions, substitutions, adjacent swaps) of at most a third of the name
// (at least 1, at most 3), or a name that ends with or begins with what was given
// ("tricubic" for cc-tricubic), so a suggestion is never a guess far from the typing.
#include <string>
#include <vector>

namespace bcc {

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits), case-sensitive.
int edit_distance(const std::string& a, const std::string& b);

// The closest names (ties all kept, in the order given); empty when none is close.
std::vector<std::string> closest_names(const std::string& given, const std::vector<std::string>& names);

// ": did you mean 'a'?" or ": did you mean 'a' or 'b'?", or "" when none is close; it goes
// right after the quoted name in a message.
std::string did_you_mean(const std::string& given, const std::vector<std::string>& names);

}  // namespace bcc
