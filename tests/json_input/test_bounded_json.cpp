#include <catch2/catch.hpp>

#include <sstream>
#include <string>

#include "cgpip/json_input/bounded_json.hpp"

using namespace cgpip;

namespace {

// `[[...[1]...]]` nested `depth` levels deep: the value 1 sits at parser depth `depth`.
std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + "1" + std::string(static_cast<std::size_t>(depth), ']');
}

}  // namespace

TEST_CASE("json_input: documents up to the depth limit parse, deeper ones are refused while they are read") {
  CHECK(parse_bounded_json(nested(kMaxJsonDepth - 1)).is_array());
  CHECK_THROWS_WITH(parse_bounded_json(nested(kMaxJsonDepth)), Catch::Contains("nested deeper than 32 levels"));
  // A million levels: parsed as is, this value would overflow the stack wherever it is copied or dumped.
  const std::string deep = "{\"fitness\": " + nested(1'000'000) + "}";
  CHECK_THROWS_AS(parse_bounded_json(deep), JsonInputError);
  std::istringstream stream(deep);
  CHECK_THROWS_WITH(parse_bounded_json(stream), Catch::Contains("nested deeper"));
  CHECK(parse_bounded_json(R"({"a": {"b": [1, 2, {"c": null}]}})")["a"]["b"][2].contains("c"));
}

TEST_CASE("json_input: a document that is not JSON is refused with the parser's reason") {
  CHECK_THROWS_WITH(parse_bounded_json("{\"graph_length\": "), Catch::StartsWith("not valid JSON ("));
  CHECK_THROWS_WITH(parse_bounded_json(""), Catch::StartsWith("not valid JSON ("));
  CHECK_THROWS_WITH(parse_bounded_json("[1] trailing"), Catch::StartsWith("not valid JSON ("));
}

TEST_CASE("json_input: values are shown bounded, containers by their size only") {
  CHECK(shown(nlohmann::json(std::string(1000, 'x'))).size() < 50);
  CHECK(shown(nlohmann::json(std::string(1000, 'x'))).ends_with("..."));
  CHECK(shown(nlohmann::json("cells")) == "\"cells\"");
  CHECK(shown(nlohmann::json::array({1, 2, 3})) == "an array of 3");
  CHECK(shown(nlohmann::json::object({{"a", 1}})) == "an object of 1");
  CHECK(shown(nlohmann::json(2.5)) == "2.5");
  CHECK(shown(nlohmann::json(nullptr)) == "null");
}
