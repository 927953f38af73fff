#pragma once
// The genome file format: versioned JSON that names functions instead of numbering them, so a file
// stays readable and survives changes to the order of the function table.
//
// Version 2, a detector (detector.hpp): what best.json and an export's pruned.json hold.
//
//   {"format": "cgpip-genome", "version": 2, "input_count": 7, "threshold": 131.2,
//    "nodes": [{"function": "gauss2", "connections": [3, 1], "p0": 12.5, "p1": 3, "p2": -4,
//               "frequency": 2, "orientation": -1}, ...],
//    "detector": {"fitness_type": "mcc", "inverted": false, "endpoint": "genome-threshold"},
//    "meta": {...}}
//
// A genome whose endpoint genes (endpoint.hpp) are not the defaults also holds
//    "endpoint": {"kind": "adaptive", "block_radius": 12, "offset": -3}
// and a detector's "endpoint" then repeats that kind. Genomes of the thesis' search never have the member, so
// their files are what builds before endpoints wrote; a file with an "otsu" or "adaptive" detector is refused by
// those builds, which would otherwise run it with the global threshold.
//
// Version 1 is the same without "detector": a genome alone. It is what genome_to_json writes for the messages
// between server and islands and for the job store, which carry genomes, not detectors. Version-1 files
// written as best.json by earlier builds still load as detectors: their polarity and fitness type come from
// meta's "inverted" and "fitness_type", defaulting to not inverted and mcc when absent.
//
// Version 3, a vote of detectors (vote.hpp), which `cgpip train --vote N` writes as best.json:
//
//   {"format": "cgpip-genome", "version": 3,
//    "vote": {"quorum": 2, "members": [<a version-2 document without meta>, ...]}, "meta": {...}}
//
// A vote of one member is written as version 2, its detector, so that votes cost nothing where they are not used
// and earlier builds read those files. Earlier builds refuse version 3 by its number.
//
// "meta" is free-form (seed, dataset, images, pruning, ...) and not interpreted when reading, except for
// those two members of a version-1 file.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip {

inline constexpr int kGenomeFormatVersion = 1;    // a genome alone
inline constexpr int kDetectorFormatVersion = 2;  // a genome with its detector fields
inline constexpr int kVoteFormatVersion = 3;      // a vote of detectors
// Larger files are refused unread: a genome of kMaxGraphLength nodes takes about 15 MB.
inline constexpr std::uintmax_t kMaxGenomeFileBytes = 64u << 20;

// Thrown for a corrupt or out-of-range genome; the message names the field, e.g.
// "genome: nodes[4].function: unknown function 'blur9'".
class GenomeFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Version 1.
nlohmann::json genome_to_json(const Genome& genome, const nlohmann::json& meta = nlohmann::json::object());
// The genome of a version 1 or 2 document.
Genome genome_from_json(const nlohmann::json& json);

// Version 2. meta must not hold "inverted" or "fitness_type" (version 1 kept them there; a version-2 file
// holds them once, in "detector"): they are dropped.
nlohmann::json detector_to_json(const Detector& detector, const nlohmann::json& meta = nlohmann::json::object());

struct DetectorFile {
  Detector detector;
  nlohmann::json meta = nlohmann::json::object();  // always an object
  int version = kDetectorFormatVersion;            // as read
};
// Versions 1 and 2; a version-3 file is refused with a message that says it is a vote of how many detectors.
DetectorFile detector_from_json(const nlohmann::json& json);

void save_detector(const std::filesystem::path& file, const Detector& detector,
                   const nlohmann::json& meta = nlohmann::json::object());
// Messages of a GenomeFormatError thrown here start with the file name.
DetectorFile load_detector(const std::filesystem::path& file);

// Version 3, or version 2 for a vote of one; validate(vote) must hold.
nlohmann::json vote_to_json(const Vote& vote, const nlohmann::json& meta = nlohmann::json::object());

struct VoteFile {
  Vote vote;
  nlohmann::json meta = nlohmann::json::object();  // always an object
  int version = kVoteFormatVersion;                // as read
};
// Versions 1 to 3: a file of one detector is the vote of that one. The messages of errors in a member name it,
// e.g. "genome: vote.members[2].nodes[4].function: unknown function 'blur9'".
VoteFile vote_from_json(const nlohmann::json& json);
void save_vote(const std::filesystem::path& file, const Vote& vote,
               const nlohmann::json& meta = nlohmann::json::object());
// Messages of a GenomeFormatError thrown here start with the file name.
VoteFile load_vote(const std::filesystem::path& file);

// A version-1 file of a genome alone (bench keeps evolved genomes so).
void save_genome(const std::filesystem::path& file, const Genome& genome,
                 const nlohmann::json& meta = nlohmann::json::object());
// The genome of a version 1 or 2 file; the message of a GenomeFormatError thrown here starts with the file name.
Genome load_genome(const std::filesystem::path& file);
// The JSON of a file that people share: refused unread when larger than max_bytes ("... more than <what> may
// hold"), and when nested deeper than kMaxJsonDepth or not JSON; each message starts with the file name.
nlohmann::json read_json_file(const std::filesystem::path& file, std::uintmax_t max_bytes, const std::string& what);
// The "meta" object of a genome file, or an empty object.
nlohmann::json load_genome_meta(const std::filesystem::path& file);

}  // namespace cgpip
