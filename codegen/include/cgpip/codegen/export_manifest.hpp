#pragma once
// export.json: the one description of an export folder's layout, written by export_detector and read by every
// tool that takes an export (cgpip deploy, the bridge), so that no reader guesses file names or scans for them.
//
//   {"format": "cgpip-export", "version": 1,
//    "class": "BlueCupFilter", "target": "plain",
//    "files": {"header": "BlueCupFilter.hpp", "source": "BlueCupFilter.cpp", "runtime": "cgpip_ops.hpp",
//              "detector": "pruned.json", "graph": "graph.svg", "report": "report.html",
//              "instances": "cgpip_instances.hpp"},
//    "plugin_abi_version": 2,
//    "endpoint": {"kind": "adaptive", "block_radius": 12, "offset": -3},
//    "instances": "watershed",
//    "scores": {"before": {"training": {"fitness": 0.21, "mcc": 0.79}, "validation": {"fitness": 0.3, "mcc": 0.7}},
//               "after": {...}}}
//
// "files" names every file the export wrote, by role, relative to the folder; graph and report are null when
// they were not written. "detector" is the genome file (genome_json.hpp) the code was generated from.
// "files.module", "files.main" and "files.cmake" are the rfmodule target's RFModule header, main.cpp and
// CMakeLists.txt, and null for the others (a manifest without them reads as null).
// "plugin_abi_version" (plain target only; null for icvision and rfmodule) is the version of deploy/plugin_abi.h that the
// generated class is shaped for: `cgpip deploy` refuses an export of another version rather than guess.
// "endpoint" is how the detector's output becomes its mask, the genome's endpoint genes (endpoint.hpp; kind
// "genome-threshold", "otsu" or "adaptive"), so that a reader knows what the code runs without decoding the genome;
// null for a filter (Type A). Manifests written before endpoints were genes have no such field: they ended in the
// global threshold, and read back so.
// "instances" is how the class's instances() splits its mask into objects, "components" or "watershed"
// (label_instances.hpp), and "files.instances" the header that does it; both are null when the export was not asked
// for instances (`cgpip export --instances`), and a manifest without them, written before exports could label
// instances, reads as such. `cgpip deploy` ignores them: the plugin ABI carries masks only.
// "vote" is {"members": 4, "quorum": 2} for a vote of detectors (genome/vote.hpp; export_vote), whose "endpoint" is
// then null since each member has its own; null, or absent in manifests written before votes, for one detector.
// "scores" are null without images; a score set holds "mcc" (mcc detectors) or "mean_abs_error" (mae filters).
//
// Export folders are shared between people, so reading checks every field, bounds the file's size, and
// refuses a path that leaves the folder (absolute, "..", or through a link) and a class name that is not a
// C++ identifier (deploy writes it into the code it compiles).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/instances/label_instances.hpp"

namespace cgpip::codegen {

inline constexpr std::string_view kExportManifestName = "export.json";
inline constexpr std::string_view kExportManifestFormat = "cgpip-export";
inline constexpr int kExportManifestVersion = 1;
inline constexpr std::uintmax_t kMaxExportManifestBytes = 1u << 20;
// The plugin ABI (deploy/plugin_abi.h) whose wrapper the plain target's class is shaped for (the endpoint's
// kThreshold or kBlockRadius and kOffset, kInverse, apply, applyPlanes). Kept here because codegen sits below deploy;
// deploy static_asserts that it equals CGPIP_PLUGIN_ABI_VERSION, so the two cannot drift apart.
inline constexpr unsigned kPluginAbiVersion = 2;

struct ExportFiles {
  std::string header, source, runtime, detector;
  std::optional<std::string> graph, report;
  std::optional<std::string> instances;  // cgpip_instances.hpp, with an instance method
  // The rfmodule target's module header, main.cpp and CMakeLists.txt; null for the other targets.
  std::optional<std::string> module, main, cmake;
};

struct ScoreSummary {
  double fitness = 1.0;
  std::optional<double> mcc, mean_abs_error;
  bool operator==(const ScoreSummary&) const = default;
};

struct ExportScores {
  ScoreSummary training;
  std::optional<ScoreSummary> validation;
  bool operator==(const ExportScores&) const = default;
};

struct ManifestVote {
  int members = 2, quorum = 1;
  bool operator==(const ManifestVote&) const = default;
};

struct ExportManifest {
  std::string class_name;
  ExportTarget target = ExportTarget::plain;
  ExportFiles files;
  std::optional<unsigned> plugin_abi_version;
  std::optional<EndpointGenes> endpoint;                      // detectors only
  std::optional<ManifestVote> vote;                           // a vote of detectors; endpoint is then null
  std::optional<cgpip::instances::InstanceMethod> instances;  // null: the class makes only the mask
  std::optional<ExportScores> before, after;                  // before and after pruning
};

// The message names the field (and, from load_manifest, the file), never the bad value unbounded.
class ExportManifestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json manifest_to_json(const ExportManifest& manifest);
ExportManifest manifest_from_json(const nlohmann::json& json);

// dir/export.json.
void save_manifest(const std::filesystem::path& dir, const ExportManifest& manifest);
ExportManifest load_manifest(const std::filesystem::path& dir);

// dir/relative, refused (ExportManifestError) when relative is empty, absolute, holds "." or "..", or when an
// existing file it names resolves outside dir through a symbolic link.
std::filesystem::path export_file(const std::filesystem::path& dir, const std::string& relative);

}  // namespace cgpip::codegen
