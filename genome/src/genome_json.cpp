#include "cgpip/genome/genome_json.hpp"

#include <fstream>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

using nlohmann::json;

json genome_to_json(const Genome& g, const json& meta) {
  json nodes = json::array();
  for (const Node& n : g.nodes) {
    nodes.push_back({{"function", std::string(function_info(n.function).name)},
                     {"connections", {n.connections[0], n.connections[1]}},
                     {"p0", n.params.p0},
                     {"p1", n.params.p1},
                     {"p2", n.params.p2},
                     {"frequency", n.params.frequency},
                     {"orientation", n.params.orientation}});
  }
  json j = {{"format", "cgpip-genome"},
            {"version", kGenomeFormatVersion},
            {"input_count", g.input_count},
            {"threshold", g.threshold},
            {"nodes", std::move(nodes)}};
  if (!meta.empty()) j["meta"] = meta;
  return j;
}

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw GenomeFormatError("genome: " + field + ": " + why);
}

const json& member(const json& object, const std::string& key, const std::string& field) {
  if (!object.is_object()) fail(field, "expected an object");
  const auto it = object.find(key);
  if (it == object.end()) fail(field.empty() ? key : field + "." + key, "missing");
  return *it;
}

int get_int(const json& object, const std::string& key, const std::string& field) {
  const json& v = member(object, key, field);
  const std::string name = field.empty() ? key : field + "." + key;
  if (!v.is_number_integer()) fail(name, "expected an integer, got " + v.dump());
  const auto value = v.get<long long>();
  if (value < -1'000'000'000LL || value > 1'000'000'000LL) fail(name, "value " + v.dump() + " is out of range");
  return static_cast<int>(value);
}

double get_real(const json& object, const std::string& key, const std::string& field) {
  const json& v = member(object, key, field);
  if (!v.is_number()) fail(field.empty() ? key : field + "." + key, "expected a number, got " + v.dump());
  return v.get<double>();
}

}  // namespace

Genome genome_from_json(const json& j) {
  if (!j.is_object()) fail("(top level)", "expected a JSON object");
  const json& format = member(j, "format", "");
  if (format != "cgpip-genome") fail("format", "expected \"cgpip-genome\", got " + format.dump());
  const int version = get_int(j, "version", "");
  if (version != kGenomeFormatVersion)
    fail("version", "unsupported version " + std::to_string(version) + " (this build reads " +
                        std::to_string(kGenomeFormatVersion) + ")");
  Genome g;
  g.input_count = get_int(j, "input_count", "");
  g.threshold = get_real(j, "threshold", "");
  const json& nodes = member(j, "nodes", "");
  if (!nodes.is_array() || nodes.empty()) fail("nodes", "expected a non-empty array");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string at = "nodes[" + std::to_string(i) + "]";
    const json& n = nodes[i];
    Node node;
    const json& name = member(n, "function", at);
    if (!name.is_string()) fail(at + ".function", "expected a function name, got " + name.dump());
    const auto index = find_function(name.get<std::string>());
    if (!index) fail(at + ".function", "unknown function '" + name.get<std::string>() + "'");
    node.function = *index;
    const json& c = member(n, "connections", at);
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
      fail(at + ".connections", "expected two integers, got " + c.dump());
    for (int k = 0; k < 2; ++k) {
      const auto v = c[static_cast<std::size_t>(k)].get<long long>();
      node.connections[static_cast<std::size_t>(k)] =
          static_cast<int>(std::clamp<long long>(v, -1'000'000'000LL, 1'000'000'000LL));
    }
    node.params.p0 = get_real(n, "p0", at);
    node.params.p1 = get_int(n, "p1", at);
    node.params.p2 = get_int(n, "p2", at);
    node.params.frequency = get_int(n, "frequency", at);
    node.params.orientation = get_int(n, "orientation", at);
    g.nodes.push_back(node);
  }
  if (const std::string problem = validate(g); !problem.empty()) throw GenomeFormatError("genome: " + problem);
  return g;
}

void save_genome(const std::filesystem::path& file, const Genome& genome, const json& meta) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << genome_to_json(genome, meta).dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

namespace {

json read_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw GenomeFormatError(file.string() + ": cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw GenomeFormatError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

Genome load_genome(const std::filesystem::path& file) {
  const json j = read_json(file);
  try {
    return genome_from_json(j);
  } catch (const GenomeFormatError& e) {
    throw GenomeFormatError(file.string() + ": " + e.what());
  }
}

json load_genome_meta(const std::filesystem::path& file) {
  const json j = read_json(file);
  const auto it = j.find("meta");
  return it != j.end() && it->is_object() ? *it : json::object();
}

}  // namespace cgpip
