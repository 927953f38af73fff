#include "cpp_text.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace cgpip::codegen {

std::string cpp_double(double value) {
  if (std::isnan(value)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(value))
    return value > 0 ? "std::numeric_limits<double>::infinity()" : "-std::numeric_limits<double>::infinity()";
  char buf[64];
  // Without a precision, to_chars writes the shortest text that parses back to the same double.
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) throw std::logic_error("cpp_double: to_chars failed");
  std::string text(buf, end);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string camel_identifier(std::string_view name) {
  std::string out;
  bool upper = true;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) && u < 128) {
      out += upper ? static_cast<char>(std::toupper(u)) : c;
      upper = false;
    } else {
      upper = true;
    }
  }
  if (out.empty()) return "Evolved";
  if (std::isdigit(static_cast<unsigned char>(out[0]))) out.insert(out.begin(), 'F');
  return out;
}

std::string fill_call(std::string_view call, const std::vector<std::string>& inputs, const NodeParams& p) {
  std::string out;
  for (std::size_t i = 0; i < call.size();) {
    if (call[i] != '{') {
      out += call[i++];
      continue;
    }
    const std::size_t close = call.find('}', i);
    if (close == std::string_view::npos) throw std::logic_error("fill_call: unclosed '{' in " + std::string(call));
    const std::string_view field = call.substr(i + 1, close - i - 1);
    if (field == "0" || field == "1") {
      const std::size_t k = field == "0" ? 0 : 1;
      if (k >= inputs.size())
        throw std::logic_error("fill_call: " + std::string(call) + " needs input " + std::string(field));
      out += inputs[k];
    } else if (field == "p0") {
      out += cpp_double(p.p0);
    } else if (field == "p1") {
      out += std::to_string(p.p1);
    } else if (field == "p2") {
      out += std::to_string(p.p2);
    } else if (field == "f") {
      out += std::to_string(p.frequency);
    } else if (field == "o") {
      out += std::to_string(p.orientation);
    } else {
      throw std::logic_error("fill_call: unknown field {" + std::string(field) + "} in " + std::string(call));
    }
    i = close + 1;
  }
  return out;
}

std::string replace_all(std::string text, std::string_view token, std::string_view by) {
  for (std::size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + by.size()))
    text.replace(at, token.size(), by);
  return text;
}

std::string comment_lines(const std::vector<std::string>& lines, std::string_view prefix) {
  std::string out;
  for (const std::string& line : lines) {
    // No trailing blanks on empty comment lines.
    out += line.empty() ? prefix.substr(0, prefix.find_last_not_of(' ') + 1) : prefix;
    out += line;
    out += '\n';
  }
  return out;
}

}  // namespace cgpip::codegen
