// Small text helpers shared by every reader of user input and every
// writer of a command line.
#pragma once

#include <string>
#include <vector>

namespace hst {

// The closest of `candidates` to `word` when it is close enough to be a
// plausible typo, else an empty string ("did you mean" in messages).
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

// `text` cut to at most `limit` characters (with "..." and the full length):
// a message quotes what the user typed, never an unbounded value.
std::string shortened(const std::string& text, std::size_t limit = 60);

// `text` as one word for a POSIX shell: single-quoted, each ' as '\''.
std::string shell_quoted(const std::string& text);

// The items with `separator` between them.
std::string join(const std::vector<std::string>& items, const std::string& separator);

// Whether `text` is well-formed UTF-8 (what JSON text must be).
bool is_valid_utf8(const std::string& text);

}  // namespace hst
