#include "cgpip/server/job_settings.hpp"

#include <cmath>

#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip {

nlohmann::json to_json(const JobSettings& s) {
  return {{"fitness", std::string(to_string(s.fitness))},
          {"graph_length", s.graph_length},
          {"seed", s.seed},
          {"sync_interval", s.sync_interval},
          {"max_evaluations", s.stop.max_evaluations},
          {"target_fitness", s.stop.target_fitness},
          {"time_limit_seconds", s.stop.time_limit_seconds},
          {"endpoints", s.search.endpoints.to_string()},
          {"parsimony", s.search.parsimony},
          {"parsimony_price", s.search.parsimony_price},
          {"augment", s.search.augment},
          {"mirror", s.search.mirror},
          {"selection_share", s.search.selection_share},
          {"fitness_aggregate", std::string(to_string(s.search.aggregate))},
          {"objectives", s.search.time_objective ? "quality,time" : "quality"},
          {"restart_after", s.search.restart_after}};
}

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw SettingsError("settings: " + field + ": " + why);
}

template <typename T>
T integer_field(const nlohmann::json& j, const char* field, T fallback, T low, T high) {
  if (!j.contains(field)) return fallback;
  const auto& v = j.at(field);
  if (!v.is_number_integer()) bad(field, "expected an integer, got " + shown(v));
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(high)) bad(field, std::to_string(u) + " is above " + std::to_string(high));
    if (static_cast<T>(u) < low) bad(field, std::to_string(u) + " is below " + std::to_string(low));
    return static_cast<T>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < static_cast<std::int64_t>(low) || static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(high))
    bad(field, std::to_string(i) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  return static_cast<T>(i);
}

double real_field(const nlohmann::json& j, const char* field, double fallback, double low, double high) {
  if (!j.contains(field)) return fallback;
  const auto& v = j.at(field);
  if (!v.is_number()) bad(field, "expected a number, got " + shown(v));
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < low || d > high)
    bad(field, shown(v) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  return d;
}

}  // namespace

JobSettings job_settings_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw SettingsError("settings: expected a JSON object");
  JobSettings s;
  if (j.contains("fitness")) {
    const auto& f = j.at("fitness");
    const auto type = f.is_string() ? parse_fitness_type(f.get<std::string>()) : std::nullopt;
    if (!type) bad("fitness", "expected \"mcc\" or \"mae\", got " + shown(f));
    s.fitness = *type;
  }
  s.graph_length = integer_field<int>(j, "graph_length", s.graph_length, 1, 10000);
  s.seed = integer_field<std::uint64_t>(j, "seed", s.seed, 0, UINT64_MAX);
  s.sync_interval = integer_field<int>(j, "sync_interval", s.sync_interval, 1, 1000000);
  s.stop.max_evaluations = integer_field<std::uint64_t>(j, "max_evaluations", s.stop.max_evaluations, 0, UINT64_MAX);
  s.stop.target_fitness = real_field(j, "target_fitness", s.stop.target_fitness, 0.0, 1e9);
  s.stop.time_limit_seconds = real_field(j, "time_limit_seconds", s.stop.time_limit_seconds, 0.0, 1e9);
  if (j.contains("endpoints")) {
    const auto& e = j.at("endpoints");
    // Bounded before parsing: the list of three names is short, and the text may come from the network.
    const auto kinds = e.is_string() && e.get_ref<const std::string&>().size() <= 64
                           ? EndpointKinds::parse(e.get_ref<const std::string&>())
                           : std::nullopt;
    if (!kinds) bad("endpoints", "expected a list of genome-threshold, otsu and adaptive, such as \"otsu,adaptive\"");
    s.search.endpoints = *kinds;
  }
  if (j.contains("parsimony")) {
    if (!j.at("parsimony").is_boolean()) bad("parsimony", "expected true or false");
    s.search.parsimony = j.at("parsimony").get<bool>();
  }
  s.search.parsimony_price =
      real_field(j, "parsimony_price", s.search.parsimony_price, 0.0, SearchSettings::kMaxParsimonyPrice);
  s.search.augment = integer_field<int>(j, "augment", s.search.augment, 0, SearchSettings::kMaxAugment);
  s.search.mirror = integer_field<int>(j, "mirror", s.search.mirror, 0, SearchSettings::kMaxMirror);
  s.search.selection_share =
      real_field(j, "selection_share", s.search.selection_share, 0.0, SearchSettings::kMaxSelectionShare);
  if (j.contains("fitness_aggregate")) {
    const auto& a = j.at("fitness_aggregate");
    const auto aggregate = a.is_string() ? parse_mcc_aggregate(a.get_ref<const std::string&>()) : std::nullopt;
    if (!aggregate) bad("fitness_aggregate", "expected pooled, per-image or ap50");
    s.search.aggregate = *aggregate;
  }
  s.search.restart_after =
      integer_field<std::uint64_t>(j, "restart_after", s.search.restart_after, 0, SearchSettings::kMaxRestartAfter);
  if (j.contains("objectives")) {
    const auto& o = j.at("objectives");
    if (!o.is_string() || (o != "quality" && o != "quality,time"))
      bad("objectives", "expected quality or quality,time");
    s.search.time_objective = o == "quality,time";
  }
  return s;
}

}  // namespace cgpip
