#pragma once
// report.html of an export: one self-contained file (the SVG inline, pictures as data: URIs) with the
// filter's graph, its code, its training and validation scores before and after pruning, overlays of its
// detections, its time per frame, and how it labels instances when it was exported with them.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/codegen/detector_scores.hpp"
#include "cgpip/codegen/frame_timing.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/instances/label_instances.hpp"

namespace cgpip::codegen {

struct ReportTiming {
  FrameTiming pruned, unpruned;
};

struct ReportData {
  std::string class_name;
  std::string source;   // the genome file exported
  std::string dataset;  // name and root, or empty
  FitnessType type = FitnessType::mcc;
  double threshold = 0;    // the genome's; read by the global threshold only
  EndpointGenes endpoint;  // how the output becomes the mask (mcc detectors)
  bool inverted = false;
  std::optional<cgpip::instances::InstanceMethod> instances;  // the class also labels the objects of its mask
  std::optional<PruneResult> pruning;
  std::optional<DetectorScores> before, after;  // scores of the unpruned and the pruned program
  int active_nodes = 0, operations = 0;         // of the exported program
  std::vector<ReportTiming> timings;
  std::string timing_note;
  std::string svg;  // empty: svg_problem says why
  std::string svg_problem;
  std::vector<std::pair<std::string, cv::Mat>> overlays;  // name, BGR picture
  std::vector<std::pair<std::string, std::string>> code;  // file name, text
  std::vector<std::string> notes;
  // A vote of detectors: each member, and how many must mark a pixel; then the paragraph on the endpoint and the
  // graph above give way to these. Empty for one detector.
  struct Member {
    std::string endpoint;  // endpoint_label
    std::optional<DetectorScores> scores;
    int operations = 0;
    std::string svg, svg_problem;
  };
  std::vector<Member> members;
  int quorum = 0;
  // --objectives quality,time: the run's front (detector_front.hpp's front_svg) and a line on which point this is.
  std::string front_svg, front_note;
};

std::string report_html(const ReportData& data);

}  // namespace cgpip::codegen
