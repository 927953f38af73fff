#include "program_listing.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cpp_text.hpp"

namespace cgpip::codegen {

namespace {

std::string hex_mask(unsigned mask) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02xu", mask);
  return buf;
}

unsigned plane_mask(const std::vector<int>& planes) {
  unsigned m = 0;
  for (const int p : planes) m |= 1u << p;
  return m;
}

std::string operand_expression(const Phenotype& program, const Operand& o) {
  return o.kind == Operand::Kind::plane ? plane_variable(o.index, program.input_count)
                                        : node_variable(program.ops[static_cast<std::size_t>(o.index)]);
}

std::string plane_list(const std::vector<int>& planes, int count) {
  std::string out;
  for (const int p : planes) out += (out.empty() ? "" : ", ") + plane_variable(p, count);
  return out;
}

// The statements of output(): the planes it reads, one statement per operation, the result.
std::string program_body(const Phenotype& program) {
  std::ostringstream o;
  o << "  checkPlanes(planes);\n";
  for (const int p : planes_read(program))
    o << "  const cv::Mat& " << plane_variable(p, program.input_count) << " = planes[" << p << "];\n";
  for (const Operation& op : program.ops) {
    const FunctionInfo& f = function_info(op.function);
    std::vector<std::string> inputs;
    for (const Operand& in : op.inputs) inputs.push_back(operand_expression(program, in));
    // Arity-0 functions take only the frame size from their argument, which the interpreter gives as plane 0.
    if (inputs.empty()) inputs.push_back(plane_variable(0, program.input_count));
    o << "\n  // " << operation_comment(op) << "\n";
    o << "  const cv::Mat " << node_variable(op) << " = " << fill_call(f.call, inputs, op.params) << ";\n";
  }
  o << "\n";
  if (program.output.kind == Operand::Kind::plane)
    o << "  return " << operand_expression(program, program.output) << ".clone();\n";
  else
    o << "  return " << operand_expression(program, program.output) << ";\n";
  return o.str();
}

// The constants of the endpoint, with what an engineer tuning the robot needs to know about the mask. The global
// threshold's text is the one exports had before endpoints were genes, so that their code does not change.
std::string endpoint_declarations(const EndpointGenes& e, double threshold, bool inverted) {
  std::ostringstream o;
  switch (e.kind) {
    case EndpointKind::global_threshold:
      o << "  // A pixel belongs to the object when the output is above kThreshold (with kInverse: at or below it),\n"
           "  // compared exactly as a double, as in training.\n";
      o << "  static constexpr double kThreshold = " << cpp_double(threshold) << ";\n";
      break;
    case EndpointKind::otsu:
      o << "  // A pixel belongs to the object when the output, rounded and saturated to 0..255, is above Otsu's\n"
        << "  // threshold (with kInverse: at or below it). Otsu's threshold is chosen anew on each image from\n"
        << "  // its own histogram, so the mask follows scenes brighter or darker than the training images;\n"
        << "  // there is no threshold constant to tune.\n";
      break;
    case EndpointKind::adaptive: {
      const int side = 2 * e.block_radius + 1;
      o << "  // A pixel belongs to the object when the output, rounded and saturated to 0..255, is above the mean of\n"
        << "  // the (2 * kBlockRadius + 1)-pixel square around it (" << side << "x" << side
        << " pixels, the image border\n"
        << "  // replicated) minus kOffset (with kInverse: at or below it). The threshold follows shading across the\n"
        << "  // image; a negative kOffset asks for pixels brighter than their surroundings, a positive one lets\n"
        << "  // slightly darker ones in.\n";
      o << "  static constexpr int kBlockRadius = " << e.block_radius << ";\n";
      o << "  static constexpr int kOffset = " << e.offset << ";\n";
      break;
    }
  }
  o << "  static constexpr bool kInverse = " << (inverted ? "true" : "false") << ";\n";
  return o.str();
}

std::string endpoint_call(EndpointKind kind) {
  switch (kind) {
    case EndpointKind::otsu:
      return "cgpip::ops::otsu_mask(output(planes), kInverse)";
    case EndpointKind::adaptive:
      return "cgpip::ops::adaptive_mask(output(planes), kBlockRadius, kOffset, kInverse)";
    case EndpointKind::global_threshold:
      break;
  }
  return "cgpip::ops::binarize(output(planes), kThreshold, kInverse)";
}

// The instance members, with why a mask is not enough and what the method does with touching objects, for an
// engineer choosing between the two.
std::string instances_declarations(instances::InstanceMethod method, bool frame_entry) {
  std::ostringstream o;
  o << "\n"
       "  // The objects of the mask, one label each (CV_32SC1: background 0, objects 1..n, the same mask always\n"
       "  // numbered the same), for counting or measuring them: a mask says which pixels are object, not which\n"
       "  // pixels are the same object.\n";
  if (method == instances::InstanceMethod::watershed)
    o << "  // Split by a marker-controlled watershed of the mask's distance transform (cgpip_instances.hpp), so\n"
         "  // that touching objects, such as cells or nuclei, are split at the neck between them.\n";
  else
    o << "  // Each 8-connected blob of the mask is one object (cgpip_instances.hpp): touching objects count as\n"
         "  // one, but a blob is never cut.\n";
  o << "  // These are the labels `cgpip apply --instances " << instances::to_string(method)
    << "` gives the same mask, pixel for pixel.\n";
  if (frame_entry) o << "  static cv::Mat instances(const cv::Mat& frame);\n  // The same from planes built already.\n";
  o << "  static cv::Mat instancesFromPlanes(const std::vector<cv::Mat>& planes);\n";
  return o.str();
}

std::string instances_definitions(instances::InstanceMethod method, bool frame_entry) {
  const std::string call = "cgpip::instances::runtime::label_instances(";
  const std::string method_name = "cgpip::instances::InstanceMethod::" + std::string(instances::to_string(method));
  const std::string why =
      method == instances::InstanceMethod::watershed
          ? "  // The mask alone, without output(planes) as the relief, as `cgpip apply --instances` labels it: the\n"
            "  // watershed floods the mask's own distance transform, so the labels follow the objects' shapes.\n"
          : "";
  std::ostringstream o;
  if (frame_entry)
    o << "cv::Mat @C@::instances(const cv::Mat& frame) {\n"
      << why << "  return " << call << "apply(frame), " << method_name << ");\n"
      << "}\n\n";
  o << "cv::Mat @C@::instancesFromPlanes(const std::vector<cv::Mat>& planes) {\n"
    << why << "  return " << call << "applyPlanes(planes), " << method_name << ");\n"
    << "}\n\n";
  return o.str();
}

constexpr const char* kPlanesFromFrame =
    R"(std::vector<cv::Mat> @C@::planesFromFrame(const cv::Mat& frame, unsigned which) {
  // cgpip's frame_to_planes: an 8-bit BGR frame (grey as three equal channels, BGRA without alpha); grey by
  // BGR2GRAY, hue, saturation and value by BGR2HSV_FULL (the hue circle spans 0..255), each plane as float.
  cv::Mat bgr;
  if (frame.type() == CV_8UC3) {
    bgr = frame;
  } else if (frame.type() == CV_8UC1) {
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  } else if (frame.type() == CV_8UC4) {
    cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
  } else {
    throw std::invalid_argument("@C@: expected an 8-bit BGR, grey or BGRA frame, got " + cv::typeToString(frame.type()));
  }
  std::vector<cv::Mat> planes(kPlaneCount);
  cv::Mat channel;
  if (which & 0x01u) {
    cv::cvtColor(bgr, channel, cv::COLOR_BGR2GRAY);
    channel.convertTo(planes[0], CV_32F);
  }
  for (int k = 1; k <= 3; ++k) {
    if (!(which & (1u << k))) continue;
    cv::extractChannel(bgr, channel, 3 - k);  // red, green and blue are BGR channels 2, 1 and 0
    channel.convertTo(planes[k], CV_32F);
  }
  if (which & 0x70u) {
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
    for (int k = 4; k <= 6; ++k) {
      if (!(which & (1u << k))) continue;
      cv::extractChannel(hsv, channel, k - 4);
      channel.convertTo(planes[k], CV_32F);
    }
  }
  return planes;
}
)";

}  // namespace

std::string plane_variable(int plane, int plane_count) {
  if (plane_count == kColourPlanes) return std::string(colour_plane_names()[static_cast<std::size_t>(plane)]);
  return "plane" + std::to_string(plane);
}

std::string node_variable(const Operation& op) { return "node" + std::to_string(op.genome_node); }

std::string genes_read_text(const Operation& op, const std::string& separator, const std::string& equals) {
  const FunctionInfo& f = function_info(op.function);
  std::string genes;
  auto add = [&](const char* name, const std::string& value) {
    genes += (genes.empty() ? "" : separator) + name + equals + value;
  };
  if (f.genes & kGeneP0) add("P0", cpp_double(op.params.p0));
  if (f.genes & kGeneP1) add("P1", std::to_string(op.params.p1));
  if (f.genes & kGeneP2) add("P2", std::to_string(op.params.p2));
  if (f.genes & kGeneFrequency) add("F", std::to_string(op.params.frequency));
  if (f.genes & kGeneOrientation) add("O", std::to_string(op.params.orientation));
  return genes;
}

std::string operation_comment(const Operation& op) {
  const FunctionInfo& f = function_info(op.function);
  const std::string genes = genes_read_text(op, ", ", " = ");
  std::string text(f.name);
  if (!genes.empty()) text += ", " + genes;
  return text + ": " + std::string(f.doc);
}

std::vector<int> planes_read(const Phenotype& program) {
  std::vector<int> planes;
  auto use = [&](const Operand& o) {
    if (o.kind == Operand::Kind::plane) planes.push_back(o.index);
  };
  for (const Operation& op : program.ops) {
    if (op.inputs.empty()) planes.push_back(0);
    for (const Operand& in : op.inputs) use(in);
  }
  use(program.output);
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
  return planes;
}

std::string endpoint_label(const EndpointGenes& e, const std::string& threshold, bool inverted) {
  std::string text;
  switch (e.kind) {
    case EndpointKind::global_threshold:
      text = (inverted ? "output <= " : "output > ") + threshold;
      break;
    case EndpointKind::otsu:
      text = "Otsu per image";
      break;
    case EndpointKind::adaptive: {
      const std::string side = std::to_string(2 * e.block_radius + 1);
      text = "adaptive " + side + "x" + side + ", offset " + std::to_string(e.offset);
      break;
    }
  }
  return inverted ? text + " (inverted)" : text;
}

std::string instances_label(instances::InstanceMethod method) {
  return method == instances::InstanceMethod::watershed ? "watershed, touching objects split at their necks"
                                                        : "connected components, touching objects count as one";
}

std::string public_member_declarations(const FilterShape& s) {
  const Phenotype& p = *s.program;
  const std::vector<int> used = planes_read(p);
  std::ostringstream o;
  if (s.frame_entry()) {
    o << "  // The input planes, in this order: grey, red, green, blue, hue, saturation, value (CV_32FC1, 0..255).\n";
  } else {
    o << "  // The input planes (CV_32FC1, nominally 0..255), one per layer of the input.\n";
  }
  o << "  static constexpr int kPlaneCount = " << p.input_count << ";\n";
  if (s.frame_entry()) {
    o << "  // Bit k is set when the program reads plane k (" << plane_list(used, p.input_count)
      << "); the others may be left empty.\n";
    o << "  static constexpr unsigned kUsedPlanes = " << hex_mask(plane_mask(used)) << ";\n";
  }
  if (s.binary) o << endpoint_declarations(p.endpoint, p.threshold, s.inverted);
  o << "\n";
  const char* result = s.binary ? "The object mask (CV_8UC1: object 255, background 0)"
                                : "The filtered image (CV_8UC1: the output rounded and saturated to 0..255)";
  if (s.frame_entry()) {
    o << "  // " << result
      << " of a BGR frame (CV_8UC3;\n"
         "  // CV_8UC1 grey and CV_8UC4 BGRA frames are accepted too).\n"
         "  static cv::Mat apply(const cv::Mat& frame);\n";
  }
  o << "  // " << (s.frame_entry() ? "The same from planes built already" : result)
    << " (kPlaneCount CV_32FC1 images of one size).\n"
       "  static cv::Mat applyPlanes(const std::vector<cv::Mat>& planes);\n"
       "  // The program's output before the "
    << (s.binary ? "threshold" : "saturation")
    << " (CV_32FC1).\n"
       "  static cv::Mat output(const std::vector<cv::Mat>& planes);\n";
  if (s.frame_entry()) {
    o << "  // The planes of a frame, computed exactly as cgpip computed them in training. Only the planes whose\n"
         "  // bit is set in `which` are filled; the others are left empty.\n"
         "  static std::vector<cv::Mat> planesFromFrame(const cv::Mat& frame, unsigned which = 0x7fu);\n";
  }
  if (s.instances) o << instances_declarations(*s.instances, s.frame_entry());
  return o.str();
}

std::string private_member_declarations(const FilterShape&) {
  return "  // Throws std::invalid_argument unless every plane the program reads is a CV_32FC1 image of one size.\n"
         "  static void checkPlanes(const std::vector<cv::Mat>& planes);\n";
}

std::string member_definitions(const FilterShape& s) {
  const Phenotype& p = *s.program;
  const std::vector<int> used = planes_read(p);
  std::ostringstream o;
  if (s.frame_entry())
    o << "cv::Mat @C@::apply(const cv::Mat& frame) { return applyPlanes(planesFromFrame(frame, kUsedPlanes)); }\n\n";
  o << "cv::Mat @C@::applyPlanes(const std::vector<cv::Mat>& planes) {\n";
  if (s.binary)
    o << "  return " << endpoint_call(p.endpoint.kind) << ";\n";
  else
    o << "  return cgpip::ops::saturate8(output(planes));\n";
  o << "}\n\n";
  o << "cv::Mat @C@::output(const std::vector<cv::Mat>& planes) {\n" << program_body(p) << "}\n\n";
  if (s.frame_entry()) o << kPlanesFromFrame << "\n";
  if (s.instances) o << instances_definitions(*s.instances, s.frame_entry());
  o << "void @C@::checkPlanes(const std::vector<cv::Mat>& planes) {\n"
       "  if (planes.size() != static_cast<std::size_t>(kPlaneCount))\n"
       "    throw std::invalid_argument(\"@C@: expected \" + std::to_string(kPlaneCount) + \" planes, got \" +\n"
       "                                std::to_string(planes.size()));\n"
       "  const int used[] = {";
  for (std::size_t i = 0; i < used.size(); ++i) o << (i ? ", " : "") << used[i];
  o << "};\n"
       "  for (const int k : used) {\n"
       "    const cv::Mat& plane = planes[static_cast<std::size_t>(k)];\n"
       "    if (plane.empty() || plane.type() != CV_32FC1 || plane.size() != "
       "planes[static_cast<std::size_t>(used[0])].size())\n"
       "      throw std::invalid_argument(\"@C@: plane \" + std::to_string(k) + \" must be a CV_32FC1 image of the "
       "frame size\");\n"
       "  }\n"
       "}\n";
  return replace_all(o.str(), "@C@", s.class_name);
}

std::string vote_public_declarations(const VoteShape& s) {
  const Phenotype& first = *s.programs.front();
  std::vector<int> used;
  for (const Phenotype* p : s.programs)
    for (const int k : planes_read(*p))
      if (std::find(used.begin(), used.end(), k) == used.end()) used.push_back(k);
  std::sort(used.begin(), used.end());
  std::ostringstream o;
  if (s.frame_entry())
    o << "  // The input planes, in this order: grey, red, green, blue, hue, saturation, value (CV_32FC1, 0..255).\n";
  else
    o << "  // The input planes (CV_32FC1, nominally 0..255), one per layer of the input.\n";
  o << "  static constexpr int kPlaneCount = " << first.input_count << ";\n";
  if (s.frame_entry())
    o << "  // Bit k is set when a member reads plane k (" << plane_list(used, first.input_count)
      << "); the others may be left empty.\n"
      << "  static constexpr unsigned kUsedPlanes = " << hex_mask(plane_mask(used)) << ";\n";
  o << "  // A vote of kMembers detectors, each evolved by a search of its own: a pixel belongs to the object when at\n"
       "  // least kQuorum of them mark it. Independent runs err on different pixels of new images, and the vote\n"
       "  // keeps what most of them agree on.\n"
    << "  static constexpr int kMembers = " << s.programs.size() << ";\n"
    << "  static constexpr int kQuorum = " << s.quorum << ";\n\n";
  if (s.frame_entry())
    o << "  // The object mask (CV_8UC1: object 255, background 0) of a BGR frame (CV_8UC3;\n"
         "  // CV_8UC1 grey and CV_8UC4 BGRA frames are accepted too).\n"
         "  static cv::Mat apply(const cv::Mat& frame);\n";
  o << "  // "
    << (s.frame_entry() ? "The same from planes built already" : "The object mask (CV_8UC1: object 255, background 0)")
    << " (kPlaneCount CV_32FC1 images of one size).\n"
       "  static cv::Mat applyPlanes(const std::vector<cv::Mat>& planes);\n";
  if (s.frame_entry())
    o << "  // The planes of a frame, computed exactly as cgpip computed them in training. Only the planes whose\n"
         "  // bit is set in `which` are filled; the others are left empty.\n"
         "  static std::vector<cv::Mat> planesFromFrame(const cv::Mat& frame, unsigned which = 0x7fu);\n";
  if (s.instances) o << instances_declarations(*s.instances, s.frame_entry());
  return o.str();
}

std::string vote_definitions(const VoteShape& s) {
  std::ostringstream o;
  if (s.frame_entry())
    o << "cv::Mat @C@::apply(const cv::Mat& frame) { return applyPlanes(planesFromFrame(frame, kUsedPlanes)); }\n\n";
  o << "cv::Mat @C@::applyPlanes(const std::vector<cv::Mat>& planes) {\n"
       "  // Each member's mask, then the pixels that at least kQuorum of them mark (cgpip::ops::vote).\n"
       "  return cgpip::ops::vote(\n      {";
  for (std::size_t i = 0; i < s.member_classes.size(); ++i)
    o << (i ? ",\n       " : "") << s.member_classes[i] << "::applyPlanes(planes)";
  o << "},\n      kQuorum);\n}\n\n";
  if (s.frame_entry())
    o << "std::vector<cv::Mat> @C@::planesFromFrame(const cv::Mat& frame, unsigned which) {\n"
      << "  return " << s.member_classes.front() << "::planesFromFrame(frame, which);\n}\n\n";
  if (s.instances) o << instances_definitions(*s.instances, s.frame_entry());
  return replace_all(o.str(), "@C@", s.class_name);
}

}  // namespace cgpip::codegen
