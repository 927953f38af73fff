#pragma once
// Untrusted JSON. nlohmann's parser keeps its own stack, but dump(), copies and comparisons of a value recurse
// once per level, so a document nested a million levels deep parses and then overflows the stack wherever it
// is copied or shown. No cgpip document nests deeper than a few levels, so deeper ones are refused while they
// are read, before any value exists; and error messages show a value through shown(), never dump().

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace cgpip {

// Deeper than any document cgpip writes (job settings, genomes, manifests nest 4 levels at most).
inline constexpr int kMaxJsonDepth = 32;

// What a refused document gets; the message says why: "nested deeper than 32 levels" or "not valid JSON (...)".
class JsonInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json parse_bounded_json(std::string_view text);
nlohmann::json parse_bounded_json(std::istream& in);

// A value for an error message, at most about 50 characters and without recursion: an object or array is
// named, a string cut at 40 characters, a number, boolean or null written out.
std::string shown(const nlohmann::json& value);

}  // namespace cgpip
