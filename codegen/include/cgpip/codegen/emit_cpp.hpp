#pragma once
// Readable C++ from a decoded program (CGP-IP.md "Generated code"; thesis listings 3.1 to 3.5).
//
// The generated filter is one class, <Name>Filter, with one statement per operation, named after its genome
// node (`const cv::Mat node12 = cgpip::ops::gauss2(node7, 5, 3);`) and commented with the function, its
// genes and its documentation, reading the named input planes and ending with the threshold. It depends only
// on OpenCV (core, imgproc) and on the runtime header written next to it, which is functions/ops.hpp itself
// (runtime_header.hpp): the generated code and the interpreter call the same functions with the same
// (canonical) genes, so they compute the same pixels. Genes are printed exactly: P0 and the threshold as the
// shortest decimal that reads back as the same double, the others as ints.
//
// Targets:
//   plain     <Name>Filter.hpp/.cpp: static apply(frame) -> mask, applyPlanes(planes) -> mask,
//             output(planes) -> the unthresholded output, planesFromFrame(frame) -> the 7 planes;
//   icvision  <Name>Filter.h/.cpp: the same class deriving from icVision's EvolvedFilterModule, whose
//             runFilter() reads InputImages (ROBOT-INTERFACES.md 2a) and returns the mask as a 32F image;
//   rfmodule  the plain class, and <Name>FilterModule.hpp, main.cpp and CMakeLists.txt: a YARP RFModule, as
//             current iCub vision modules are, reading ImageOf<PixelRgb> on <name>/img:i and writing the mask
//             (ImageOf<PixelMono>) with the image's envelope on <name>/mask:o; built against an installed YARP.
//
// With an instance method (detectors only, either target) the class also has instancesFromPlanes(planes) and, with
// apply(frame), instances(frame) -> CV_32SC1 labels of the objects of its mask, computed by
// instances/instances_runtime.hpp, written next to the code as cgpip_instances.hpp: the labels of
// cgpip::instances::label_instances(mask, method), as `cgpip apply --instances` computes them.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgpip/genome/phenotype.hpp"
#include "cgpip/instances/label_instances.hpp"

namespace cgpip::codegen {

enum class ExportTarget { plain, icvision, rfmodule };

struct EmitOptions {
  std::string name = "Evolved";          // the class is <camel-cased name>Filter
  bool binary = true;                    // Type B (mask) or Type A (filtered image)
  bool inverted = false;                 // the detector's training MCC is negative: invert the threshold
  std::vector<std::string> description;  // comment lines at the top of each file (origin, scores)
  // How instances(frame) splits the mask into objects; none: the class makes only the mask.
  std::optional<cgpip::instances::InstanceMethod> instances;
};

struct GeneratedFile {
  std::string name;  // file name, no folder
  std::string text;
};

struct GeneratedCode {
  std::string class_name;
  // The header, the source, the runtime header, [the instances header], [the RFModule's files].
  std::vector<GeneratedFile> files;
  const GeneratedFile& source() const { return files.at(1); }
  const GeneratedFile& header() const { return files.at(0); }
  const GeneratedFile& runtime() const { return files.at(2); }
  // The file of this name, or nullptr.
  const GeneratedFile* file(std::string_view name) const;
  // cgpip_instances.hpp, only when the filter labels instances.
  const GeneratedFile* instances_runtime() const;
};

// The rfmodule target's files beside the class: its module header, main.cpp and CMakeLists.txt.
struct RfModuleFileNames {
  std::string module, main, cmake;
};
RfModuleFileNames rfmodule_file_names(const std::string& class_name);

// "blue cup" -> "BlueCupFilter" (a valid C++ identifier ending in "Filter").
std::string filter_class_name(std::string_view name);

// Throws std::invalid_argument for an icVision or RFModule filter of a program that does not read 7 colour planes,
// and for
// instances of a filter (Type A), which has no mask to split.
GeneratedCode emit_filter(const Phenotype& program, const EmitOptions& options, ExportTarget target);

// A vote of detectors (genome/vote.hpp) as one class, <Name>Filter, with the same entry points as a detector's
// (apply, applyPlanes, planesFromFrame, kPlaneCount, kUsedPlanes; no output(), since a vote has no one output),
// and kMembers and kQuorum. Each member is a detector's class of its own, <Name>Member<k>Filter, in the same two
// files, and the vote's applyPlanes calls cgpip::ops::vote on their masks, as the interpreter does. options.inverted
// is unused: each member has its own polarity. Targets plain and rfmodule; an icVision filter is one program, so
// that target is refused (std::invalid_argument), as a vote of fewer than 2 members is.
struct VoteMemberCode {
  const Phenotype* program = nullptr;
  bool inverted = false;
};
GeneratedCode emit_vote(const std::vector<VoteMemberCode>& members, int quorum, const EmitOptions& options,
                        ExportTarget target);

// Writes every file into dir (created if needed).
void write_generated(const GeneratedCode& code, const std::filesystem::path& dir);

}  // namespace cgpip::codegen
