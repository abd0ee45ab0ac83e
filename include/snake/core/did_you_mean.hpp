#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace snake {

/// The closest of `candidates` to `word` by edit distance, if it is close enough to be a typo
/// (within two edits, or a third of the word): the "did you mean" of every diagnostic.
std::optional<std::string> did_you_mean(std::string_view word,
                                        const std::vector<std::string>& candidates);

}  // namespace snake
