#pragma once
// A job's settings: what `cgpip submit` sends, what the store keeps as JSON and what islands are told.
// Read from JSON that may come from the network, so every field is checked and an error names it.

#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cgpip/genome/genome.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/search_settings.hpp"
#include "cgpip/server/stop_criteria.hpp"

namespace cgpip {

class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JobSettings {
  FitnessType fitness = FitnessType::mcc;
  int graph_length = kDefaultGraphLength;
  std::uint64_t seed = 1;
  int sync_interval = 10;  // generations between an island's syncs (the thesis: 10)
  StopCriteria stop;
  // The thesis' search unless a submitter says otherwise: a job stored by an earlier build, which knew no other,
  // resumes as it began.
  SearchSettings search;
};

nlohmann::json to_json(const JobSettings& settings);
// Missing fields take their defaults; a field of the wrong type or out of range is a SettingsError.
JobSettings job_settings_from_json(const nlohmann::json& json);

}  // namespace cgpip
