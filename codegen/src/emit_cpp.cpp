#include "cgpip/codegen/emit_cpp.hpp"

#include <fstream>
#include <stdexcept>

#include "cgpip/codegen/runtime_header.hpp"
#include "cpp_text.hpp"
#include "emit_icvision.hpp"
#include "emit_rfmodule.hpp"
#include "program_listing.hpp"

namespace cgpip::codegen {

namespace {

std::string preamble(const std::string& class_name, const EmitOptions& options) {
  std::vector<std::string> lines = {class_name + ": " + (options.binary ? "an object detector" : "an image filter") +
                                        " evolved by cgpip (Cartesian Genetic Programming for Image Processing)",
                                    "and exported by `cgpip export`."};
  if (!options.description.empty()) lines.emplace_back("");
  for (const std::string& d : options.description) lines.push_back(d);
  if (options.instances) {
    lines.insert(lines.end(), {"",
                               "It depends only on OpenCV (core, imgproc) and on " + std::string(kRuntimeHeaderName) +
                                   " and " + std::string(kInstancesHeaderName) + ", written next",
                               "to it: the very code cgpip trained it with and splits masks into instances with, so",
                               "it computes the same pixels and the same labels. C++17."});
    return comment_lines(lines);
  }
  lines.insert(lines.end(), {"",
                             "It depends only on OpenCV (core, imgproc) and on " + std::string(kRuntimeHeaderName) +
                                 ", written next to it: the very functions",
                             "cgpip trained it with, so it computes the same pixels. C++17."});
  return comment_lines(lines);
}

// The #include lines of the runtime headers, for the source file.
std::string runtime_includes(const FilterShape& shape) {
  std::string out = "#include \"" + std::string(kRuntimeHeaderName) + "\"\n";
  if (shape.instances) out += "#include \"" + std::string(kInstancesHeaderName) + "\"\n";
  return out;
}

// The header and source of the plain target around `classes` (their declarations) and `definitions`.
std::vector<GeneratedFile> plain_files(const std::string& c, const std::string& top, const std::string& classes,
                                       const std::string& includes, const std::string& definitions) {
  std::string header = top + "\n#pragma once\n\n#include <vector>\n\n#include <opencv2/core.hpp>\n\n" + classes;
  std::string source =
      top + "\n#include \"" + c + ".hpp\"\n\n#include <cstddef>\n#include <stdexcept>\n#include <string>\n\n" +
      "#include <opencv2/core/check.hpp>\n#include <opencv2/imgproc.hpp>\n\n" + includes + "\n" + definitions;
  return {{c + ".hpp", std::move(header)}, {c + ".cpp", std::move(source)}};
}

// After the class's own files: the runtime header, the instances header, the RFModule's files.
void add_support_files(GeneratedCode& code, const FilterShape& shape, const std::string& top, ExportTarget target) {
  code.files.push_back({std::string(kRuntimeHeaderName), std::string(runtime_header_text())});
  // Only when asked for: a filter without instances includes no such header, and an export writes only files its
  // code needs.
  if (shape.instances) code.files.push_back({std::string(kInstancesHeaderName), std::string(instances_header_text())});
  if (target == ExportTarget::rfmodule)
    for (GeneratedFile& f : rfmodule_files(shape, top)) code.files.push_back(std::move(f));
}

std::string class_declaration(const FilterShape& shape) {
  return "class " + shape.class_name + " {\n public:\n" + public_member_declarations(shape) + "\n private:\n" +
         private_member_declarations(shape) + "};\n";
}

}  // namespace

std::string filter_class_name(std::string_view name) {
  std::string c = camel_identifier(name);
  const std::string suffix = "Filter";
  if (c.size() < suffix.size() || c.compare(c.size() - suffix.size(), suffix.size(), suffix) != 0) c += suffix;
  return c;
}

GeneratedCode emit_filter(const Phenotype& program, const EmitOptions& options, ExportTarget target) {
  GeneratedCode code;
  code.class_name = filter_class_name(options.name);
  if (options.instances && !options.binary)
    throw std::invalid_argument("instances need a detector that makes a mask (mcc), not a filter");
  FilterShape shape{code.class_name, &program, options.binary, options.inverted, options.instances};
  const std::string top = preamble(code.class_name, options);
  if (target != ExportTarget::plain && !shape.frame_entry())
    throw std::invalid_argument(std::string(target == ExportTarget::icvision ? "an icVision" : "an RFModule") +
                                " filter reads the 7 colour planes of camera frames; this program reads " +
                                std::to_string(program.input_count));
  if (target == ExportTarget::icvision) {
    code.files = icvision_files(shape, top, runtime_includes(shape));
  } else {
    code.files = plain_files(shape.class_name, top, class_declaration(shape), runtime_includes(shape),
                             member_definitions(shape));
  }
  add_support_files(code, shape, top, target);
  return code;
}

GeneratedCode emit_vote(const std::vector<VoteMemberCode>& members, int quorum, const EmitOptions& options,
                        ExportTarget target) {
  if (members.size() < 2) throw std::invalid_argument("a vote's class needs at least 2 members");
  if (quorum < 1 || quorum > static_cast<int>(members.size()))
    throw std::invalid_argument("quorum " + std::to_string(quorum) + " of a vote of " + std::to_string(members.size()));
  if (!options.binary) throw std::invalid_argument("a vote is of detectors (masks), not of filters");
  if (target == ExportTarget::icvision)
    throw std::invalid_argument("an icVision filter is one evolved program; a vote exports as plain or rfmodule");
  GeneratedCode code;
  code.class_name = filter_class_name(options.name);
  VoteShape vote{code.class_name, {}, {}, quorum, options.instances};
  std::vector<FilterShape> shapes;
  for (std::size_t i = 0; i < members.size(); ++i) {
    vote.member_classes.push_back(filter_class_name(options.name + " member " + std::to_string(i + 1)));
    vote.programs.push_back(members[i].program);
    if (members[i].program->input_count != members.front().program->input_count)
      throw std::invalid_argument("the members of a vote read different numbers of planes");
    shapes.push_back({vote.member_classes.back(), members[i].program, true, members[i].inverted, std::nullopt});
  }
  if (target != ExportTarget::plain && !vote.frame_entry())
    throw std::invalid_argument("an RFModule filter reads the 7 colour planes of camera frames; this vote reads " +
                                std::to_string(members.front().program->input_count));
  EmitOptions described = options;
  described.description.insert(described.description.begin(), "A vote of " + std::to_string(members.size()) +
                                                                  " detectors: a pixel is the object where at least " +
                                                                  std::to_string(quorum) + " of them mark it.");
  const std::string top = preamble(code.class_name, described);
  const std::string& c = code.class_name;
  std::string classes, definitions;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    classes += "// Member " + std::to_string(i + 1) + " of the vote " + c + ".\n" + class_declaration(shapes[i]) + "\n";
    definitions += member_definitions(shapes[i]) + "\n";
  }
  classes += "class " + c + " {\n public:\n" + vote_public_declarations(vote) + "};\n";
  definitions += vote_definitions(vote);
  const FilterShape whole{c, members.front().program, true, false, options.instances};
  code.files = plain_files(c, top, classes, runtime_includes(whole), definitions);
  add_support_files(code, whole, top, target);
  return code;
}

const GeneratedFile* GeneratedCode::file(std::string_view name) const {
  for (const GeneratedFile& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

const GeneratedFile* GeneratedCode::instances_runtime() const { return file(kInstancesHeaderName); }

void write_generated(const GeneratedCode& code, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const GeneratedFile& f : code.files) {
    std::ofstream out(dir / f.name, std::ios::binary | std::ios::trunc);
    out << f.text;
    if (!out) throw std::runtime_error("cannot write " + (dir / f.name).string());
  }
}

}  // namespace cgpip::codegen
