#pragma once
// The parts of a generated filter that the plain and the icVision targets share: the program as one C++
// statement per operation, the plane conversion of cgpip's frame_to_planes, and the entry points.

#include <optional>
#include <string>
#include <vector>

#include "cgpip/genome/phenotype.hpp"
#include "cgpip/instances/label_instances.hpp"

namespace cgpip::codegen {

// Variable of input plane k: grey, red, green, blue, hue, saturation, value for 7 planes, else planeK.
std::string plane_variable(int plane, int plane_count);
// Variable of an operation's result: node<first genome node that computes it>.
std::string node_variable(const Operation& op);
// The genes the operation's function reads, e.g. "P1 = 5, P2 = 3" with separator ", " and equals " = ".
std::string genes_read_text(const Operation& op, const std::string& separator, const std::string& equals);
// "gauss2, P1 = 5, P2 = 3: Gaussian blur ...": the function, the genes it reads and its table doc.
std::string operation_comment(const Operation& op);
// The planes the program reads, ascending. An arity-0 operation reads plane 0 for its size, as the
// interpreter does.
std::vector<int> planes_read(const Phenotype& program);

struct FilterShape {
  std::string class_name;
  const Phenotype* program = nullptr;
  bool binary = true;  // Type B: a mask; Type A: the output saturated to 8 bit
  bool inverted = false;
  std::optional<cgpip::instances::InstanceMethod> instances;  // binary only: instances() and instancesFromPlanes()
  bool frame_entry() const { return program->input_count == 7; }
};

// The endpoint in a few words, for pictures and reports: "output > 90", "Otsu per image", "adaptive 25x25,
// offset -3", with " (inverted)" after an inverted one. `threshold` is the global threshold as it is to be shown.
std::string endpoint_label(const EndpointGenes& endpoint, const std::string& threshold, bool inverted);

// What the instance method does to touching objects, in a few words, for the report and the export's summary:
// "watershed, touching objects split at their necks", "connected components, touching objects count as one".
std::string instances_label(cgpip::instances::InstanceMethod method);

// A vote's class (genome/vote.hpp): the members are classes of their own (FilterShape each, named member_classes),
// and the vote's class runs them all on the same planes and keeps the pixels that at least `quorum` mark.
struct VoteShape {
  std::string class_name;
  std::vector<std::string> member_classes;
  std::vector<const Phenotype*> programs;  // of the members, in order
  int quorum = 1;
  std::optional<cgpip::instances::InstanceMethod> instances;
  bool frame_entry() const { return programs.front()->input_count == 7; }
};
std::string vote_public_declarations(const VoteShape& shape);
std::string vote_definitions(const VoteShape& shape);

// The public static members, as declared in the class body (indented by two spaces).
std::string public_member_declarations(const FilterShape& shape);
// The private static members.
std::string private_member_declarations(const FilterShape& shape);
// The definitions of all of them, for the .cpp file.
std::string member_definitions(const FilterShape& shape);

}  // namespace cgpip::codegen
