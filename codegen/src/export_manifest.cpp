#include "cgpip/codegen/export_manifest.hpp"

#include <cmath>
#include <fstream>

#include "cgpip/genome/vote.hpp"
#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip::codegen {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* target_name(ExportTarget t) {
  switch (t) {
    case ExportTarget::icvision:
      return "icvision";
    case ExportTarget::rfmodule:
      return "rfmodule";
    case ExportTarget::plain:
      break;
  }
  return "plain";
}

json score_json(const ScoreSummary& s) {
  json j = {{"fitness", s.fitness}};
  if (s.mcc) j["mcc"] = *s.mcc;
  if (s.mean_abs_error) j["mean_abs_error"] = *s.mean_abs_error;
  return j;
}

json scores_json(const std::optional<ExportScores>& s) {
  if (!s) return nullptr;
  return {{"training", score_json(s->training)},
          {"validation", s->validation ? score_json(*s->validation) : json(nullptr)}};
}

json optional_text(const std::optional<std::string>& s) { return s ? json(*s) : json(nullptr); }

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw ExportManifestError("export manifest: " + field + ": " + why);
}

std::string bounded(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 40) + "..."; }

void only_keys(const json& object, std::initializer_list<const char*> keys, const std::string& field) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const char* k : keys) known = known || key == k;
    if (!known) fail((field.empty() ? "" : field + ".") + bounded(key), "unknown field");
  }
}

const json& member(const json& object, const char* key, const std::string& field) {
  const std::string name = field.empty() ? key : field + "." + key;
  const auto it = object.find(key);
  if (it == object.end()) fail(name, "missing");
  return *it;
}

const json& object_member(const json& object, const char* key, const std::string& field) {
  const json& v = member(object, key, field);
  if (!v.is_object()) fail(field.empty() ? key : field + "." + key, "expected an object, got " + shown(v));
  return v;
}

std::string text_member(const json& object, const char* key, const std::string& field) {
  const json& v = member(object, key, field);
  if (!v.is_string()) fail(field.empty() ? key : field + "." + key, "expected a string, got " + shown(v));
  return v.get<std::string>();
}

double number_member(const json& object, const char* key, const std::string& field) {
  const json& v = member(object, key, field);
  const std::string name = field.empty() ? key : field + "." + key;
  if (!v.is_number()) fail(name, "expected a number, got " + shown(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(name, "not finite");
  return d;
}

// Lexically inside the folder: relative, and every component a plain name.
std::string checked_path(const std::string& p, const std::string& field) {
  if (p.empty()) fail(field, "an empty path");
  if (p.size() > 255) fail(field, "a path of " + std::to_string(p.size()) + " characters");
  const fs::path path(p);
  if (path.is_absolute() || path.has_root_path())
    fail(field, "'" + bounded(p) + "' is absolute; files must be inside the export folder");
  for (const fs::path& part : path)
    if (part == ".." || part == "." || part.empty())
      fail(field, "'" + bounded(p) + "' leaves the export folder or is not a plain relative path");
  return p;
}

std::string path_member(const json& files, const char* key) {
  return checked_path(text_member(files, key, "files"), std::string("files.") + key);
}

std::optional<std::string> optional_path_member(const json& files, const char* key) {
  const auto it = files.find(key);
  if (it == files.end() || it->is_null()) return std::nullopt;
  return path_member(files, key);
}

ScoreSummary score_from(const json& j, const std::string& field) {
  if (!j.is_object()) fail(field, "expected an object, got " + shown(j));
  only_keys(j, {"fitness", "mcc", "mean_abs_error"}, field);
  ScoreSummary s;
  s.fitness = number_member(j, "fitness", field);
  if (j.contains("mcc")) s.mcc = number_member(j, "mcc", field);
  if (j.contains("mean_abs_error")) s.mean_abs_error = number_member(j, "mean_abs_error", field);
  return s;
}

std::optional<ExportScores> scores_from(const json& scores, const char* key) {
  const std::string field = std::string("scores.") + key;
  const json& j = member(scores, key, "scores");
  if (j.is_null()) return std::nullopt;
  if (!j.is_object()) fail(field, "expected an object or null, got " + shown(j));
  only_keys(j, {"training", "validation"}, field);
  ExportScores s;
  s.training = score_from(member(j, "training", field), field + ".training");
  const json& v = member(j, "validation", field);
  if (!v.is_null()) s.validation = score_from(v, field + ".validation");
  return s;
}

json endpoint_json(const std::optional<EndpointGenes>& e) {
  if (!e) return nullptr;
  return {{"kind", std::string(to_string(e->kind))}, {"block_radius", e->block_radius}, {"offset", e->offset}};
}

int int_member(const json& object, const char* key, const std::string& field) {
  const json& v = member(object, key, field);
  if (!v.is_number_integer()) fail(field + "." + key, "expected an integer, got " + shown(v));
  const long long i = v.get<long long>();
  if (i < -1'000'000 || i > 1'000'000) fail(field + "." + key, shown(v) + " is out of range");
  return static_cast<int>(i);
}

std::optional<EndpointGenes> endpoint_from(const json& j) {
  const auto it = j.find("endpoint");
  // Written before endpoints were genes: every detector ended in the global threshold.
  if (it == j.end()) return EndpointGenes{};
  if (it->is_null()) return std::nullopt;
  if (!it->is_object()) fail("endpoint", "expected an object or null, got " + shown(*it));
  only_keys(*it, {"kind", "block_radius", "offset"}, "endpoint");
  EndpointGenes e;
  const json& kind = member(*it, "kind", "endpoint");
  const auto k = kind.is_string() ? parse_endpoint_kind(kind.get<std::string>()) : std::nullopt;
  if (!k) fail("endpoint.kind", "expected \"genome-threshold\", \"otsu\" or \"adaptive\", got " + shown(kind));
  e.kind = *k;
  e.block_radius = int_member(*it, "block_radius", "endpoint");
  e.offset = int_member(*it, "offset", "endpoint");
  if (const std::string problem = validate(e); !problem.empty()) fail("endpoint", problem);
  return e;
}

std::optional<instances::InstanceMethod> instances_from(const json& j) {
  const auto it = j.find("instances");
  // Written before exports could label instances: they made masks only.
  if (it == j.end() || it->is_null()) return std::nullopt;
  const auto method = it->is_string() ? instances::parse_instance_method(it->get<std::string>()) : std::nullopt;
  if (!method) fail("instances", "expected \"components\", \"watershed\" or null, got " + shown(*it));
  return method;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 128) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const bool letter = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
    if (!letter && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

}  // namespace

json manifest_to_json(const ExportManifest& m) {
  return {{"format", std::string(kExportManifestFormat)},
          {"version", kExportManifestVersion},
          {"class", m.class_name},
          {"target", target_name(m.target)},
          {"files",
           {{"header", m.files.header},
            {"source", m.files.source},
            {"runtime", m.files.runtime},
            {"detector", m.files.detector},
            {"graph", optional_text(m.files.graph)},
            {"report", optional_text(m.files.report)},
            {"instances", optional_text(m.files.instances)},
            {"module", optional_text(m.files.module)},
            {"main", optional_text(m.files.main)},
            {"cmake", optional_text(m.files.cmake)}}},
          {"plugin_abi_version", m.plugin_abi_version ? json(*m.plugin_abi_version) : json(nullptr)},
          {"endpoint", endpoint_json(m.endpoint)},
          {"instances", m.instances ? json(std::string(instances::to_string(*m.instances))) : json(nullptr)},
          {"vote", m.vote ? json{{"members", m.vote->members}, {"quorum", m.vote->quorum}} : json(nullptr)},
          {"scores", {{"before", scores_json(m.before)}, {"after", scores_json(m.after)}}}};
}

ExportManifest manifest_from_json(const json& j) {
  if (!j.is_object()) fail("(top level)", "expected a JSON object, got " + shown(j));
  const json& format = member(j, "format", "");
  if (format != kExportManifestFormat)
    fail("format", "expected \"" + std::string(kExportManifestFormat) + "\", got " + shown(format));
  const json& version = member(j, "version", "");
  if (!version.is_number_integer() || version.get<long long>() != kExportManifestVersion)
    fail("version", "unsupported version " + shown(version) + " (this build reads " +
                        std::to_string(kExportManifestVersion) + "; re-export with this cgpip)");
  only_keys(j,
            {"format", "version", "class", "target", "files", "plugin_abi_version", "endpoint", "instances", "vote",
             "scores"},
            "");
  ExportManifest m;
  m.class_name = text_member(j, "class", "");
  if (!is_identifier(m.class_name)) fail("class", shown(j["class"]) + " is not a C++ identifier");
  const std::string target = text_member(j, "target", "");
  if (target == "plain")
    m.target = ExportTarget::plain;
  else if (target == "icvision")
    m.target = ExportTarget::icvision;
  else if (target == "rfmodule")
    m.target = ExportTarget::rfmodule;
  else
    fail("target", "expected \"plain\", \"icvision\" or \"rfmodule\", got " + shown(j["target"]));
  const json& files = object_member(j, "files", "");
  only_keys(files,
            {"header", "source", "runtime", "detector", "graph", "report", "instances", "module", "main", "cmake"},
            "files");
  m.files.header = path_member(files, "header");
  m.files.source = path_member(files, "source");
  m.files.runtime = path_member(files, "runtime");
  m.files.detector = path_member(files, "detector");
  m.files.graph = optional_path_member(files, "graph");
  m.files.report = optional_path_member(files, "report");
  m.files.instances = optional_path_member(files, "instances");
  m.files.module = optional_path_member(files, "module");
  m.files.main = optional_path_member(files, "main");
  m.files.cmake = optional_path_member(files, "cmake");
  const bool all_module_files = m.files.module && m.files.main && m.files.cmake;
  const bool any_module_file = m.files.module || m.files.main || m.files.cmake;
  if (m.target == ExportTarget::rfmodule ? !all_module_files : any_module_file)
    fail("files.module", m.target == ExportTarget::rfmodule
                             ? "an rfmodule export names its module, main and cmake files"
                             : "only an rfmodule export has module, main and cmake files");
  const json& abi = member(j, "plugin_abi_version", "");
  if (m.target == ExportTarget::plain) {
    if (!abi.is_number_unsigned() || abi.get<unsigned long long>() == 0 || abi.get<unsigned long long>() > 1'000'000)
      fail("plugin_abi_version", "expected a positive integer for a plain export, got " + shown(abi));
    m.plugin_abi_version = static_cast<unsigned>(abi.get<unsigned long long>());
  } else if (!abi.is_null()) {
    fail("plugin_abi_version", std::string("expected null for an ") +
                                   (m.target == ExportTarget::icvision ? "icVision" : "RFModule") + " export, got " +
                                   shown(abi));
  }
  m.endpoint = endpoint_from(j);
  m.instances = instances_from(j);
  // The method and its header come together: a class that labels instances includes the header.
  if (m.instances && !m.files.instances) fail("files.instances", "missing, but \"instances\" names a method");
  if (!m.instances && m.files.instances) fail("instances", "null, but files.instances names a header");
  if (const auto v = j.find("vote"); v != j.end() && !v->is_null()) {
    if (!v->is_object()) fail("vote", "expected an object or null, got " + shown(*v));
    only_keys(*v, {"members", "quorum"}, "vote");
    ManifestVote vote{int_member(*v, "members", "vote"), int_member(*v, "quorum", "vote")};
    if (vote.members < 2 || vote.members > kMaxVoters)
      fail("vote.members", std::to_string(vote.members) + ", expected 2.." + std::to_string(kMaxVoters));
    if (vote.quorum < 1 || vote.quorum > vote.members)
      fail("vote.quorum", std::to_string(vote.quorum) + ", expected 1.." + std::to_string(vote.members));
    if (m.endpoint) fail("endpoint", "not null, but a vote's members each have their own");
    m.vote = vote;
  }
  if (m.instances && !m.endpoint && !m.vote) fail("instances", "a filter (endpoint null) makes no mask to split");
  const json& scores = object_member(j, "scores", "");
  only_keys(scores, {"before", "after"}, "scores");
  m.before = scores_from(scores, "before");
  m.after = scores_from(scores, "after");
  return m;
}

void save_manifest(const fs::path& dir, const ExportManifest& manifest) {
  const fs::path file = dir / kExportManifestName;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << manifest_to_json(manifest).dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

ExportManifest load_manifest(const fs::path& dir) {
  const fs::path file = dir / kExportManifestName;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw ExportManifestError(file.string() + ": cannot read it (" + ec.message() + ")");
  if (size > kMaxExportManifestBytes)
    throw ExportManifestError(file.string() + ": " + std::to_string(size) + " bytes, more than a manifest may hold");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ExportManifestError(file.string() + ": cannot open it");
  json j;
  try {
    j = parse_bounded_json(in);
  } catch (const JsonInputError& e) {
    throw ExportManifestError(file.string() + ": " + e.what());
  }
  try {
    return manifest_from_json(j);
  } catch (const ExportManifestError& e) {
    throw ExportManifestError(file.string() + ": " + e.what());
  }
}

fs::path export_file(const fs::path& dir, const std::string& relative) {
  const fs::path file = dir / checked_path(relative, "file");
  std::error_code ec;
  if (!fs::exists(file, ec)) return file;
  const fs::path root = fs::canonical(dir, ec);
  const fs::path real = fs::canonical(file, ec);
  if (ec) return file;
  const fs::path inside = real.lexically_relative(root);
  if (inside.empty() || *inside.begin() == "..")
    throw ExportManifestError(file.string() + ": resolves to " + bounded(real.string()) +
                              ", outside the export folder");
  return file;
}

}  // namespace cgpip::codegen
