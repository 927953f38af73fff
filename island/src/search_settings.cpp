#include "cgpip/island/search_settings.hpp"

#include <cmath>
#include <cstdio>

namespace cgpip {

// Chosen on training images alone (docs/generalisation.md), in two greedy steps of `bench_segmentation --ablation
// --inner`, which scores on held-out halves of the training images: parsimony had the highest mean MCC of the levers
// alone, and per-image fitness the highest mean added to it. The other levers stay a flag away.
SearchSettings SearchSettings::generalising() {
  SearchSettings s;
  s.endpoints = EndpointKinds::all();
  s.parsimony = true;
  s.aggregate = MccAggregate::per_image;
  return s;
}

SearchSettings SearchSettings::all_levers() {
  SearchSettings s;
  s.endpoints = EndpointKinds::all();
  s.parsimony = true;
  s.augment = 1;
  s.selection_share = 0.3;
  s.aggregate = MccAggregate::per_image;
  return s;
}

std::optional<SearchSettings> search_preset(std::string_view name) {
  if (name == "thesis") return SearchSettings::thesis();
  if (name == "default") return SearchSettings::generalising();
  if (name == "all") return SearchSettings::all_levers();
  return std::nullopt;
}

std::string describe(const SearchSettings& s) {
  std::string d = "endpoints " + s.endpoints.to_string();
  if (s.parsimony) d += "; parsimony";
  if (s.parsimony && s.parsimony_price > 0) {
    char price[32];
    std::snprintf(price, sizeof price, " at %g an operation", s.parsimony_price);
    d += price;
  }
  if (s.augment > 0) d += "; " + std::to_string(s.augment) + " photometric cop" + (s.augment == 1 ? "y" : "ies");
  if (s.mirror > 0) d += "; " + std::to_string(s.mirror) + " mirror cop" + (s.mirror == 1 ? "y" : "ies");
  if (s.selection_share > 0)
    d += "; " + std::to_string(static_cast<int>(std::lround(100 * s.selection_share))) + "% held out for selection";
  if (s.aggregate == MccAggregate::per_image) d += "; fitness per image";
  if (s.aggregate == MccAggregate::ap50) d += "; AP50 fitness";
  if (s.time_objective) d += "; objectives quality,time";
  if (s.restart_after) d += "; restart after " + std::to_string(s.restart_after) + " generations without improvement";
  if (s == SearchSettings::thesis()) d += " (the thesis' search)";
  return d;
}

}  // namespace cgpip
