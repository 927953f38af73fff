#pragma once
// The picture of a filter (thesis figure 3.21): the input planes it reads, its operations and their edges,
// each node labelled with its function and genes and, given a sample frame's planes, a thumbnail of its
// output on them; last the mask, subtitled with its endpoint ("output > 90", "Otsu per image", "adaptive 25x25,
// offset -3"). Drawn by Graphviz `dot` (Debian package graphviz), with the thumbnails inlined as data: URIs so
// that the SVG is one self-contained file.

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/phenotype.hpp"

namespace cgpip::codegen {

struct GraphSvg {
  std::string dot;      // the Graphviz source
  std::string svg;      // empty when it could not be drawn
  std::string problem;  // why not, e.g. "Graphviz `dot` is not installed (apt-get install graphviz)"
};

struct GraphOptions {
  bool binary = true;  // end with the program's endpoint (Type B) or with the 8-bit output (Type A)
  bool inverted = false;
  int thumbnail_width = 112;
  std::string dot_program = "dot";
};

// sample_planes may be empty: then the nodes have no thumbnails.
GraphSvg draw_graph(const Phenotype& program, const std::vector<cv::Mat>& sample_planes, const GraphOptions& options);

}  // namespace cgpip::codegen
