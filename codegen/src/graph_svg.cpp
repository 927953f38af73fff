#include "cgpip/codegen/graph_svg.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "base64.hpp"
#include "cgpip/codegen/run_process.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cpp_text.hpp"
#include "markup.hpp"
#include "program_listing.hpp"
#include "thumbnails.hpp"

namespace cgpip::codegen {

namespace fs = std::filesystem;

namespace {

// Labels are for reading; the code has the exact values.
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Graphviz node ids: p<plane> and n<genome node>. (Built with append: GCC 12 warns falsely about
// `"p" + std::to_string(i)` under -O2, -Wrestrict.)
std::string node_id(char kind, int index) { return std::string(1, kind).append(std::to_string(index)); }

// A scratch folder for the thumbnails dot reads, removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() / ("cgpip_graph_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Label {
  std::string title, subtitle, range;
  std::string image;  // PNG file for dot, or empty
  std::string colour;
};

std::string label_html(const Label& l) {
  std::ostringstream o;
  o << "<<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"3\" BGCOLOR=\"" << l.colour << "\">";
  o << "<TR><TD><B>" << html_escape(l.title) << "</B></TD></TR>";
  if (!l.subtitle.empty()) o << "<TR><TD>" << html_escape(l.subtitle) << "</TD></TR>";
  if (!l.image.empty()) o << "<TR><TD><IMG SRC=\"" << html_escape(l.image) << "\"/></TD></TR>";
  if (!l.range.empty()) o << "<TR><TD><FONT POINT-SIZE=\"8\">" << html_escape(l.range) << "</FONT></TD></TR>";
  o << "</TABLE>>";
  return o.str();
}

// Replaces the file references dot wrote for the thumbnails by data: URIs of the same PNG bytes.
std::string inline_images(std::string svg, const std::map<std::string, std::string>& png_of_path) {
  for (const auto& [path, png] : png_of_path)
    svg = replace_all(std::move(svg), "xlink:href=\"" + html_escape(path) + "\"",
                      "xlink:href=\"data:image/png;base64," + png + "\"");
  return svg;
}

}  // namespace

GraphSvg draw_graph(const Phenotype& program, const std::vector<cv::Mat>& planes, const GraphOptions& options) {
  GraphSvg g;
  ScratchDir scratch;
  std::map<std::string, std::string> png_of_path;  // thumbnail file -> base64 PNG
  const bool pictures = !planes.empty();
  std::vector<cv::Mat> results;
  if (pictures) results = run_operations(program, planes);

  auto picture = [&](const std::string& id, const cv::Mat& image, std::string* range, bool as_is) {
    const cv::Mat thumb =
        as_is ? scaled_to_width(image, options.thumbnail_width) : thumbnail(image, options.thumbnail_width, range);
    const std::string file = (scratch.path() / (id + ".png")).string();
    const std::string png = png_bytes(thumb);
    std::ofstream(file, std::ios::binary) << png;
    png_of_path[file] = base64(png);
    return file;
  };

  std::ostringstream dot;
  dot << "digraph filter {\n  rankdir=TB;\n  nodesep=0.25;\n  ranksep=0.35;\n"
         "  node [shape=plaintext, fontname=\"Helvetica\", fontsize=10];\n"
         "  edge [color=\"#555555\", arrowsize=0.7, fontname=\"Helvetica\", fontsize=9];\n";
  auto operand_id = [&](const Operand& o) {
    return o.kind == Operand::Kind::plane ? node_id('p', o.index)
                                          : node_id('n', program.ops[static_cast<std::size_t>(o.index)].genome_node);
  };
  for (const int p : planes_read(program)) {
    Label l{plane_variable(p, program.input_count), "input plane " + std::to_string(p), "", "", "#dbe9f6"};
    const std::string id = node_id('p', p);
    // Planes are shown as they are (0..255), the operations scaled to their own range.
    if (pictures) l.image = picture(id, ops::saturate8(planes[static_cast<std::size_t>(p)]), nullptr, true);
    dot << "  " << id << " [label=" << label_html(l) << "];\n";
  }
  for (std::size_t i = 0; i < program.ops.size(); ++i) {
    const Operation& op = program.ops[i];
    const std::string id = node_id('n', op.genome_node);
    std::string subtitle(function_info(op.function).name);
    if (const std::string genes = genes_read_text(op, " ", "="); !genes.empty()) subtitle += "  " + genes;
    Label l{node_variable(op), subtitle, "", "", "#ffffff"};
    if (pictures) l.image = picture(id, results[i], &l.range, false);
    dot << "  " << id << " [label=" << label_html(l) << "];\n";
    for (std::size_t k = 0; k < op.inputs.size(); ++k) {
      dot << "  " << operand_id(op.inputs[k]) << " -> " << id;
      if (op.inputs.size() > 1) dot << " [label=\"" << k << "\"]";
      dot << ";\n";
    }
  }
  {
    Label l;
    l.colour = "#e2f3dc";
    if (options.binary) {
      l.title = "mask";
      l.subtitle = endpoint_label(program.endpoint, short_number(program.threshold), options.inverted);
    } else {
      l.title = "filtered image";
      l.subtitle = "output saturated to 0..255";
    }
    if (pictures) {
      const cv::Mat out = program.output.kind == Operand::Kind::plane
                              ? planes[static_cast<std::size_t>(program.output.index)]
                              : results[static_cast<std::size_t>(program.output.index)];
      const cv::Mat shown = options.binary ? endpoint_mask(out, program.endpoint, program.threshold, options.inverted)
                                           : ops::saturate8(out);
      l.image = picture("out", shown, nullptr, true);
    }
    dot << "  out [label=" << label_html(l) << "];\n";
    dot << "  " << operand_id(program.output) << " -> out;\n";
  }
  dot << "}\n";
  g.dot = dot.str();

  const fs::path dot_file = scratch.path() / "graph.dot", svg_file = scratch.path() / "graph.svg";
  std::ofstream(dot_file, std::ios::binary) << g.dot;
  const ProcessResult r = run_process({options.dot_program, "-Tsvg", dot_file.string(), "-o", svg_file.string()});
  if (!r.started) {
    g.problem = "Graphviz `" + options.dot_program + "` could not be run (" + r.output +
                "); install it with `apt-get install graphviz` to get graph.svg";
    return g;
  }
  if (r.exit_code != 0) {
    g.problem = "Graphviz `" + options.dot_program + "` failed (exit " + std::to_string(r.exit_code) + "): " + r.output;
    return g;
  }
  std::ifstream in(svg_file, std::ios::binary);
  std::stringstream svg;
  svg << in.rdbuf();
  g.svg = inline_images(svg.str(), png_of_path);
  return g;
}

}  // namespace cgpip::codegen
