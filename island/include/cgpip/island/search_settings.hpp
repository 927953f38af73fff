#pragma once
// How a job searches, beyond the thesis' algorithm: the levers against overfitting 5 to 20 images. Each is off in
// thesis(), which is the algorithm of the thesis draw for draw (CGP-IP.md), so its table can be rerun as it ran.
//   endpoints        which endpoints (endpoint.hpp) the evolution may give a program;
//   parsimony        of two equally fit programs, the smaller wins: selection and the parent's replacement compare
//                    fitness, then the number of operations, so neutral drift may not grow the program;
//   parsimony_price  with parsimony, the fitness each added operation must buy (evolution_strategy.hpp): a parent
//                    grows only where its training fitness gains more than the price of the new operations;
//   augment          photometric copies (augment.hpp) of every evolution image, drawn from the job's seed;
//   mirror           mirror copies (augment.hpp) of every evolution image: 1 left-right, 2 also upside down,
//                    3 also both at once (a half turn);
//   selection_share  the share of the training images held out of the evolution: the job returns, of the bests
//                    the evolution found, the one that scores best on them (job_coordinator.hpp);
//   aggregate        per_image: a Type B fitness is the mean of each evolution image's MCC (fitness.hpp), so a
//                    program that misses the object in one image cannot make up for it where the object is large.
//   restart_after    an island whose parent has not improved for this many generations starts again from a
//                    random genome (island.hpp); the job keeps the best it gave up.
// The validation images are never among them: no lever looks at them.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "cgpip/genome/endpoint.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct SearchSettings {
  EndpointKinds endpoints = EndpointKinds::thesis();
  bool parsimony = false;
  double parsimony_price = 0;    // 0..kMaxParsimonyPrice, in fitness (1 - MCC, or MAE) per operation
  int augment = 0;               // copies per image, 0..kMaxAugment
  double selection_share = 0.0;  // 0..kMaxSelectionShare
  MccAggregate aggregate = MccAggregate::pooled;
  // --objectives quality,time: a Pareto front of fitness against estimated time beside the search, which breaks
  // fitness ties by time (evolution_strategy.hpp). The preset leaves it off.
  bool time_objective = false;
  std::uint64_t restart_after = 0;  // generations, 0 = never
  int mirror = 0;                   // mirror copies per image, 0..kMaxMirror
  static constexpr int kMaxAugment = 4;
  static constexpr int kMaxMirror = 3;
  static constexpr double kMaxParsimonyPrice = 0.1;
  static constexpr std::uint64_t kMaxRestartAfter = 1000000000;
  static constexpr double kMaxSelectionShare = 0.5;

  static SearchSettings thesis() { return {}; }
  // The default of `cgpip train` and `cgpip submit`: see docs/generalisation.md for how it was chosen.
  static SearchSettings generalising();
  // Every lever on: the endpoints, parsimony, one photometric copy, 30% held out for selection, per-image fitness.
  static SearchSettings all_levers();
  bool operator==(const SearchSettings&) const = default;
};

// "thesis", "default" or "all"; nullopt for another name.
std::optional<SearchSettings> search_preset(std::string_view name);
// One line for logs and reports, e.g. "endpoints otsu,adaptive; parsimony; 1 photometric copy; 30% for selection".
std::string describe(const SearchSettings& s);

}  // namespace cgpip
