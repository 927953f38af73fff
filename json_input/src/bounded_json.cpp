#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip {

using nlohmann::json;

namespace {

template <typename Input>
json parse(Input&& input) {
  // Called on every value and bracket with its depth, counted from 0; throwing ends the parse at once.
  const json::parser_callback_t depth_limit = [](int depth, json::parse_event_t, json&) {
    if (depth >= kMaxJsonDepth) throw JsonInputError("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return json::parse(std::forward<Input>(input), depth_limit);
  } catch (const json::exception& e) {
    throw JsonInputError(std::string("not valid JSON (") + e.what() + ")");
  }
}

}  // namespace

json parse_bounded_json(std::string_view text) { return parse(text); }
json parse_bounded_json(std::istream& in) { return parse(in); }

std::string shown(const json& v) {
  if (v.is_object()) return "an object of " + std::to_string(v.size());
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    return s.size() <= 40 ? json(s).dump() : json(s.substr(0, 40)).dump() + "...";
  }
  return v.dump();  // a number, boolean or null: short, and no recursion
}

}  // namespace cgpip
