#pragma once
// The two fitness types (Type B, mcc, for masks; Type A, mae, for image filtering); island/fitness.hpp computes them. The type lives here, below
// the island, because it is also part of what a detector is (detector.hpp): it decides whether the program's
// output becomes a mask or is the result itself, and the genome file records it.

#include <optional>
#include <string_view>

namespace cgpip {

enum class FitnessType { mcc, mae };

// "mcc" and "mae", the names the command line and the files use.
std::string_view to_string(FitnessType type);
std::optional<FitnessType> parse_fitness_type(std::string_view name);

}  // namespace cgpip
