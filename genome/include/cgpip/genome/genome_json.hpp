#pragma once
// The genome file format: versioned JSON that names functions instead of numbering them, so a file
// stays readable and survives changes to the order of the function table.
//
//   {"format": "cgpip-genome", "version": 1, "input_count": 7, "threshold": 131.2,
//    "nodes": [{"function": "gauss2", "connections": [3, 1], "p0": 12.5, "p1": 3, "p2": -4,
//               "frequency": 2, "orientation": -1}, ...],
//    "meta": {...}}
//
// "meta" is free-form (fitness, seed, ...) and ignored when reading.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cgpip/genome/genome.hpp"

namespace cgpip {

inline constexpr int kGenomeFormatVersion = 1;

// Thrown for a corrupt or out-of-range genome; the message names the field, e.g.
// "genome: nodes[4].function: unknown function 'blur9'".
class GenomeFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json genome_to_json(const Genome& genome, const nlohmann::json& meta = nlohmann::json::object());
Genome genome_from_json(const nlohmann::json& json);

void save_genome(const std::filesystem::path& file, const Genome& genome,
                 const nlohmann::json& meta = nlohmann::json::object());
// The message of a GenomeFormatError thrown here starts with the file name.
Genome load_genome(const std::filesystem::path& file);
// The "meta" object of a genome file, or an empty object.
nlohmann::json load_genome_meta(const std::filesystem::path& file);

}  // namespace cgpip
