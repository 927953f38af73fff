#include "cgpip/genome/genome_json.hpp"

#include <fstream>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

using nlohmann::json;

namespace {

json nodes_to_json(const Genome& g) {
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
  return nodes;
}

// Written only when the genes differ from their defaults, so that the genome of a thesis run (which never
// touches them) is written byte for byte as before they existed.
void put_endpoint(json& j, const Genome& g) {
  if (g.endpoint == EndpointGenes{}) return;
  j["endpoint"] = {{"kind", std::string(to_string(g.endpoint.kind))},
                   {"block_radius", g.endpoint.block_radius},
                   {"offset", g.endpoint.offset}};
}

}  // namespace

json genome_to_json(const Genome& g, const json& meta) {
  json j = {{"format", "cgpip-genome"},
            {"version", kGenomeFormatVersion},
            {"input_count", g.input_count},
            {"threshold", g.threshold},
            {"nodes", nodes_to_json(g)}};
  put_endpoint(j, g);
  if (!meta.empty()) j["meta"] = meta;
  return j;
}

json detector_to_json(const Detector& d, const json& meta) {
  json j = {{"format", "cgpip-genome"},
            {"version", kDetectorFormatVersion},
            {"input_count", d.genome.input_count},
            {"threshold", d.genome.threshold},
            {"nodes", nodes_to_json(d.genome)},
            {"detector",
             {{"fitness_type", std::string(to_string(d.fitness_type))},
              {"inverted", d.inverted},
              {"endpoint", std::string(to_string(d.genome.endpoint.kind))}}}};
  put_endpoint(j, d.genome);
  json m = meta.is_object() ? meta : json::object();
  m.erase("inverted");
  m.erase("fitness_type");
  if (!m.empty()) j["meta"] = std::move(m);
  return j;
}

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw GenomeFormatError("genome: " + field + ": " + why);
}

std::string bounded(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 40) + "..."; }

std::string path_of(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

const json& member(const json& object, const std::string& key, const std::string& field) {
  if (!object.is_object()) fail(field.empty() ? "(top level)" : field, "expected an object, got " + shown(object));
  const auto it = object.find(key);
  if (it == object.end()) fail(path_of(field, key), "missing");
  return *it;
}

int get_int(const json& object, const std::string& key, const std::string& field) {
  const json& v = member(object, key, field);
  const std::string name = path_of(field, key);
  if (!v.is_number_integer()) fail(name, "expected an integer, got " + shown(v));
  const auto value = v.get<long long>();
  if (value < -1'000'000'000LL || value > 1'000'000'000LL) fail(name, "value " + shown(v) + " is out of range");
  return static_cast<int>(value);
}

double get_real(const json& object, const std::string& key, const std::string& field) {
  const json& v = member(object, key, field);
  if (!v.is_number()) fail(path_of(field, key), "expected a number, got " + shown(v));
  return v.get<double>();
}

// The format and version members; returns the version.
int check_header(const json& j) {
  if (!j.is_object()) fail("(top level)", "expected a JSON object");
  const json& format = member(j, "format", "");
  if (format != "cgpip-genome") fail("format", "expected \"cgpip-genome\", got " + shown(format));
  const int version = get_int(j, "version", "");
  if (version < kGenomeFormatVersion || version > kVoteFormatVersion)
    fail("version", "unsupported version " + std::to_string(version) + " (this build reads " +
                        std::to_string(kGenomeFormatVersion) + " to " + std::to_string(kVoteFormatVersion) + ")");
  return version;
}

Genome genome_of(const json& j) {
  Genome g;
  g.input_count = get_int(j, "input_count", "");
  g.threshold = get_real(j, "threshold", "");
  const json& nodes = member(j, "nodes", "");
  if (!nodes.is_array() || nodes.empty()) fail("nodes", "expected a non-empty array, got " + shown(nodes));
  if (nodes.size() > static_cast<std::size_t>(GeneRanges::kMaxGraphLength))
    fail("nodes", std::to_string(nodes.size()) + " nodes, at most " + std::to_string(GeneRanges::kMaxGraphLength));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string at = "nodes[" + std::to_string(i) + "]";
    const json& n = nodes[i];
    Node node;
    const json& name = member(n, "function", at);
    if (!name.is_string()) fail(at + ".function", "expected a function name, got " + shown(name));
    const auto index = find_function(name.get<std::string>());
    if (!index) fail(at + ".function", "unknown function '" + bounded(name.get<std::string>()) + "'");
    node.function = *index;
    const json& c = member(n, "connections", at);
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
      fail(at + ".connections", "expected two integers, got " + shown(c));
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
  if (const auto it = j.find("endpoint"); it != j.end()) {
    const json& e = *it;
    if (!e.is_object()) fail("endpoint", "expected an object, got " + shown(e));
    const json& kind = member(e, "kind", "endpoint");
    const auto k = kind.is_string() ? parse_endpoint_kind(kind.get<std::string>()) : std::nullopt;
    if (!k) fail("endpoint.kind", "expected \"genome-threshold\", \"otsu\" or \"adaptive\", got " + shown(kind));
    g.endpoint.kind = *k;
    g.endpoint.block_radius = get_int(e, "block_radius", "endpoint");
    g.endpoint.offset = get_int(e, "offset", "endpoint");
    for (const auto& [key, value] : e.items())
      if (key != "kind" && key != "block_radius" && key != "offset")
        fail("endpoint." + bounded(key), "unknown field (this build knows kind, block_radius and offset)");
  }
  if (const std::string problem = validate(g); !problem.empty()) throw GenomeFormatError("genome: " + problem);
  return g;
}

json meta_of(const json& j) {
  const auto it = j.find("meta");
  if (it == j.end() || it->is_null()) return json::object();
  if (!it->is_object()) fail("meta", "expected an object, got " + shown(*it));
  return *it;
}

// Version 2: every field present and of its type.
void read_detector_fields(const json& j, Detector& d) {
  const json& fields = member(j, "detector", "");
  if (!fields.is_object()) fail("detector", "expected an object, got " + shown(fields));
  const json& type = member(fields, "fitness_type", "detector");
  const auto t = type.is_string() ? parse_fitness_type(type.get<std::string>()) : std::nullopt;
  if (!t) fail("detector.fitness_type", "expected \"mcc\" or \"mae\", got " + shown(type));
  d.fitness_type = *t;
  const json& inverted = member(fields, "inverted", "detector");
  if (!inverted.is_boolean()) fail("detector.inverted", "expected true or false, got " + shown(inverted));
  d.inverted = inverted.get<bool>();
  if (d.inverted && d.fitness_type == FitnessType::mae)
    fail("detector.inverted", "true, but a mae detector (a filter) has no threshold to invert");
  // The endpoint's genes are the genome's; this field repeats its kind, so that a build that does not know the
  // kind refuses the file instead of running the program with another endpoint.
  const json& endpoint = member(fields, "endpoint", "detector");
  const auto e = endpoint.is_string() ? parse_endpoint_kind(endpoint.get<std::string>()) : std::nullopt;
  if (!e) fail("detector.endpoint", "expected \"genome-threshold\", \"otsu\" or \"adaptive\", got " + shown(endpoint));
  if (*e != d.genome.endpoint.kind)
    fail("detector.endpoint",
         shown(endpoint) + ", but the genome's endpoint is \"" + std::string(to_string(d.genome.endpoint.kind)) + "\"");
  if (*e != EndpointKind::global_threshold && d.fitness_type == FitnessType::mae)
    fail("detector.endpoint", shown(endpoint) + ", but a mae detector (a filter) makes no mask");
  for (const auto& [key, value] : fields.items())
    if (key != "fitness_type" && key != "inverted" && key != "endpoint")
      fail("detector." + bounded(key), "unknown field (this build knows fitness_type, inverted and endpoint)");
}

// Version 1: the two members of meta that earlier builds wrote, with their defaults when absent. A member that is
// present but malformed is an error, as deploy always treated it: guessing would run a different detector.
void read_v1_fields(const json& meta, Detector& d) {
  if (const auto it = meta.find("fitness_type"); it != meta.end()) {
    const auto t = it->is_string() ? parse_fitness_type(it->get<std::string>()) : std::nullopt;
    if (!t) fail("meta.fitness_type", "expected \"mcc\" or \"mae\", got " + shown(*it));
    d.fitness_type = *t;
  }
  if (const auto it = meta.find("inverted"); it != meta.end()) {
    if (!it->is_boolean()) fail("meta.inverted", "expected true or false, got " + shown(*it));
    // A filter has no threshold, so its polarity never mattered; version 2 does not allow one.
    d.inverted = it->get<bool>() && d.fitness_type == FitnessType::mcc;
  }
}

}  // namespace

Genome genome_from_json(const json& j) {
  if (check_header(j) == kVoteFormatVersion) fail("version", "3, a vote of detectors, not one genome");
  return genome_of(j);
}

DetectorFile detector_from_json(const json& j) {
  DetectorFile f;
  f.version = check_header(j);
  if (f.version == kVoteFormatVersion) {
    const auto v = j.find("vote");
    std::string count = "detectors";
    if (v != j.end() && v->is_object())
      if (const auto m = v->find("members"); m != v->end() && m->is_array())
        count = std::to_string(m->size()) + " detectors";
    fail("version", "3, a vote of " + count + " (`cgpip train --vote`); this reads one detector");
  }
  f.detector.genome = genome_of(j);
  f.meta = meta_of(j);
  if (f.version == kDetectorFormatVersion)
    read_detector_fields(j, f.detector);
  else
    read_v1_fields(f.meta, f.detector);
  return f;
}

json vote_to_json(const Vote& v, const json& meta) {
  if (const std::string problem = validate(v); !problem.empty()) throw std::invalid_argument("vote: " + problem);
  if (v.single()) return detector_to_json(v.members.front(), meta);
  json members = json::array();
  for (const Detector& d : v.members) members.push_back(detector_to_json(d));
  json j = {{"format", "cgpip-genome"},
            {"version", kVoteFormatVersion},
            {"vote", {{"quorum", v.quorum}, {"members", std::move(members)}}}};
  if (meta.is_object() && !meta.empty()) j["meta"] = meta;
  return j;
}

VoteFile vote_from_json(const json& j) {
  VoteFile f;
  f.version = check_header(j);
  if (f.version != kVoteFormatVersion) {
    DetectorFile d = detector_from_json(j);
    f.vote = Vote::of(std::move(d.detector));
    f.meta = std::move(d.meta);
    return f;
  }
  f.meta = meta_of(j);
  const json& vote = member(j, "vote", "");
  f.vote.quorum = get_int(vote, "quorum", "vote");
  const json& members = member(vote, "members", "vote");
  if (!members.is_array() || members.empty()) fail("vote.members", "expected a non-empty array, got " + shown(members));
  if (members.size() > static_cast<std::size_t>(kMaxVoters))
    fail("vote.members", std::to_string(members.size()) + " members, at most " + std::to_string(kMaxVoters));
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::string at = "vote.members[" + std::to_string(i) + "]";
    try {
      if (!members[i].is_object()) fail(at, "expected an object, got " + shown(members[i]));
      if (const auto version = members[i].find("version");
          version == members[i].end() || *version != kDetectorFormatVersion)
        fail(at + ".version", "expected 2, a detector");
      f.vote.members.push_back(detector_from_json(members[i]).detector);
    } catch (const GenomeFormatError& e) {
      // "genome: nodes[4]..." of the member becomes "genome: vote.members[2].nodes[4]...".
      const std::string what = e.what(), prefix = "genome: ";
      if (what.rfind(prefix, 0) != 0 || what.rfind(prefix + "vote.", 0) == 0) throw;
      throw GenomeFormatError(prefix + at + "." + what.substr(prefix.size()));
    }
  }
  for (const auto& [key, value] : vote.items())
    if (key != "quorum" && key != "members")
      fail("vote." + bounded(key), "unknown field (this build knows quorum and members)");
  if (const std::string problem = validate(f.vote); !problem.empty()) fail("vote", problem);
  return f;
}

namespace {

void write_json(const std::filesystem::path& file, const json& j) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

template <class F>
auto with_file_name(const std::filesystem::path& file, F&& read) {
  try {
    return read();
  } catch (const GenomeFormatError& e) {
    throw GenomeFormatError(file.string() + ": " + e.what());
  }
}

}  // namespace

void save_genome(const std::filesystem::path& file, const Genome& genome, const json& meta) {
  write_json(file, genome_to_json(genome, meta));
}

void save_detector(const std::filesystem::path& file, const Detector& detector, const json& meta) {
  write_json(file, detector_to_json(detector, meta));
}

void save_vote(const std::filesystem::path& file, const Vote& vote, const json& meta) {
  write_json(file, vote_to_json(vote, meta));
}

VoteFile load_vote(const std::filesystem::path& file) {
  const json j = read_json_file(file, kMaxGenomeFileBytes, "a genome file");
  return with_file_name(file, [&] { return vote_from_json(j); });
}

Genome load_genome(const std::filesystem::path& file) {
  const json j = read_json_file(file, kMaxGenomeFileBytes, "a genome file");
  return with_file_name(file, [&] { return genome_from_json(j); });
}

DetectorFile load_detector(const std::filesystem::path& file) {
  const json j = read_json_file(file, kMaxGenomeFileBytes, "a genome file");
  return with_file_name(file, [&] { return detector_from_json(j); });
}

json load_genome_meta(const std::filesystem::path& file) {
  const json j = read_json_file(file, kMaxGenomeFileBytes, "a genome file");
  const auto it = j.find("meta");
  return it != j.end() && it->is_object() ? *it : json::object();
}

nlohmann::json read_json_file(const std::filesystem::path& file, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_bytes)
    throw GenomeFormatError(file.string() + ": " + std::to_string(size) + " bytes, more than " + what + " may hold (" +
                            std::to_string(max_bytes) + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw GenomeFormatError(file.string() + ": cannot open the file");
  try {
    return parse_bounded_json(in);
  } catch (const JsonInputError& e) {
    throw GenomeFormatError(file.string() + ": " + e.what());
  }
}

}  // namespace cgpip
