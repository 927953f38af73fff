#include "cgpip/codegen/report_html.hpp"

#include <cstdio>
#include <sstream>

#include "cgpip/functions/function_set.hpp"
#include "markup.hpp"
#include "program_listing.hpp"
#include "thumbnails.hpp"

namespace cgpip::codegen {

namespace {

// The SVG without its XML prolog and DOCTYPE, which are not allowed inside HTML.
std::string inline_svg(const std::string& svg) {
  const std::size_t at = svg.find("<svg");
  return at == std::string::npos ? svg : svg.substr(at);
}

std::string score_cells(const std::optional<DetectorScores>& s, FitnessType type) {
  if (!s) return "<td>–</td><td>–</td>";
  std::ostringstream o;
  if (type == FitnessType::mcc) {
    o << "<td>fitness " << num(s->training.fitness) << ", MCC " << num(s->training.mcc()) << ", accuracy "
      << num(100 * s->training.confusion.accuracy(), "%.2f") << "%</td>";
    if (s->validation) {
      o << "<td>MCC " << num(s->validation->mcc());
      if (const auto& i = s->validation_interval)
        o << " <span title=\"the central 95% of the MCC over " << i->resamples << " sets of " << i->images
          << " images drawn again with replacement\">(" << num(i->low) << ".." << num(i->high) << " over the "
          << i->images << " images redrawn)</span>";
      o << ", accuracy " << num(100 * s->validation->confusion.accuracy(), "%.2f") << "%</td>";
    } else
      o << "<td>no validation images</td>";
  } else {
    o << "<td>mean abs. error " << num(s->training.mean_abs_error) << "</td>";
    o << "<td>" << (s->validation ? "mean abs. error " + num(s->validation->mean_abs_error) : "no validation images")
      << "</td>";
  }
  return o.str();
}

constexpr const char* kStyle = R"(body{font-family:Helvetica,Arial,sans-serif;margin:2em;max-width:1200px;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ccc}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}
pre{background:#f6f6f6;border:1px solid #ddd;padding:8px;overflow-x:auto;font-size:12px}
.graph svg{max-width:100%;height:auto}.overlays figure{display:inline-block;margin:4px}
.overlays figcaption{font-size:11px}.note{color:#8a5300})";

// How the output becomes the mask: with the adaptive and Otsu endpoints there is no threshold constant, so the
// reader is told what the mask is compared with instead.
std::string endpoint_paragraph(const ReportData& d) {
  const char* side = d.inverted ? "at or below " : "above ";
  std::ostringstream o;
  o << "<p>Endpoint (" << html_escape(endpoint_label(d.endpoint, num(d.threshold, "%.17g"), d.inverted)) << "): ";
  switch (d.endpoint.kind) {
    case EndpointKind::global_threshold:
      o << "a pixel is the object when the output is " << side << html_escape(num(d.threshold, "%.17g"));
      break;
    case EndpointKind::otsu:
      o << "a pixel is the object when the output, rounded and saturated to 0..255, is " << side
        << "Otsu's threshold, chosen anew on each image";
      break;
    case EndpointKind::adaptive: {
      const int n = 2 * d.endpoint.block_radius + 1;
      o << "a pixel is the object when the output, rounded and saturated to 0..255, is " << side << "the mean of the "
        << n << "&times;" << n << " pixels around it minus " << d.endpoint.offset << " (block radius "
        << d.endpoint.block_radius << ")";
      break;
    }
  }
  o << (d.inverted ? " (the detector is inverted: its training MCC is negative)" : "") << ".</p>\n";
  return o.str();
}

// An export with instances gives labels, not only a mask: the reader is told how touching objects come out.
std::string instances_paragraph(const ReportData& d) {
  if (!d.instances) return "";
  return "<p>Instances (" + html_escape(instances_label(*d.instances)) +
         "): the filter also labels the objects of its mask, one label each (<code>instancesFromPlanes</code>, and "
         "<code>instances</code> of a frame when the class has <code>apply</code>), exactly as <code>cgpip apply "
         "--instances " +
         std::string(instances::to_string(*d.instances)) + "</code> labels the same mask.</p>\n";
}

// A vote: how its members make one mask, and each member alone, so that a reader sees what each adds.
std::string vote_paragraph(const ReportData& d) {
  std::ostringstream o;
  o << "<p>A vote of " << d.members.size() << " detectors, each evolved by a search of its own: a pixel is the "
    << "object where at least " << d.quorum << " of them mark it. Each member alone:</p>\n"
    << "<table><tr><th>member</th><th>endpoint</th><th>training</th><th>validation</th><th>operations</th></tr>\n";
  for (std::size_t i = 0; i < d.members.size(); ++i)
    o << "<tr><th>" << i + 1 << "</th><td>" << html_escape(d.members[i].endpoint) << "</td>"
      << score_cells(d.members[i].scores, FitnessType::mcc) << "<td>" << d.members[i].operations << "</td></tr>\n";
  o << "</table>\n";
  return o.str();
}

}  // namespace

std::string report_html(const ReportData& d) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(d.class_name)
    << "</title>\n<style>" << kStyle << "</style></head><body>\n";
  o << "<h1>" << html_escape(d.class_name) << ": " << (d.type == FitnessType::mcc ? "object detector" : "image filter")
    << " evolved by cgpip</h1>\n";
  o << "<p>Exported from <code>" << html_escape(d.source) << "</code>"
    << (d.dataset.empty() ? std::string() : ", trained on " + html_escape(d.dataset)) << ".</p>\n";
  for (const std::string& n : d.notes) o << "<p class=\"note\">" << html_escape(n) << "</p>\n";

  o << "<h2>Scores</h2>\n<table><tr><th></th><th>training</th><th>validation</th><th>active "
       "nodes</th><th>operations</th></tr>\n";
  if (d.pruning) {
    o << "<tr><th>as evolved</th>" << score_cells(d.before, d.type) << "<td>" << d.pruning->active_before << "</td><td>"
      << d.pruning->operations_before << "</td></tr>\n";
    o << "<tr><th>pruned (exported)</th>" << score_cells(d.after, d.type) << "<td>" << d.pruning->active_after
      << "</td><td>" << d.pruning->operations_after << "</td></tr>\n";
  } else {
    o << "<tr><th>exported (not pruned)</th>" << score_cells(d.after, d.type) << "<td>" << d.active_nodes << "</td><td>"
      << d.operations << "</td></tr>\n";
  }
  o << "</table>\n<p>Active nodes are the genome's (Algorithm 1), pass-through NOPs included; operations are the "
       "statements of the exported code.</p>\n";
  if (d.after && d.after->validation_interval)
    o << "<p>The validation MCC rests on " << d.after->validation_interval->images
      << " images; the range beside it is where 95% of the MCC falls when that many images are drawn again from "
         "them with replacement. Other images like them may well score anywhere in it.</p>\n";
  if (!d.members.empty())
    o << vote_paragraph(d) << instances_paragraph(d);
  else if (d.type == FitnessType::mcc)
    o << endpoint_paragraph(d) << instances_paragraph(d);
  if (d.pruning && !d.pruning->steps.empty()) {
    o << "<p>Pruning (NOP, then const 0, then const 255, kept when the training fitness does not get worse):</p><ul>\n";
    for (const PruneStep& s : d.pruning->steps)
      o << "<li>node" << s.node << " (" << html_escape(function_info(s.original_function).name) << ") &rarr; "
        << to_string(s.replacement) << ", fitness " << num(s.fitness) << "</li>\n";
    o << "</ul>\n";
  }

  o << "<h2>Time per frame</h2>\n";
  if (!d.timings.empty()) {
    o << "<table><tr><th>frame size</th><th>planes</th><th>pruned program</th><th>pruned total</th><th>unpruned "
         "program</th>"
         "<th>unpruned total</th></tr>\n";
    for (const ReportTiming& t : d.timings)
      o << "<tr><td>" << t.pruned.size.width << "&times;" << t.pruned.size.height << "</td><td>"
        << num(t.pruned.planes_ms, "%.3f") << " ms</td><td>" << num(t.pruned.program_ms, "%.3f") << " ms</td><td>"
        << num(t.pruned.total_ms(), "%.3f") << " ms</td><td>" << num(t.unpruned.program_ms, "%.3f") << " ms</td><td>"
        << num(t.unpruned.total_ms(), "%.3f") << " ms</td></tr>\n";
    o << "</table>\n";
  }
  if (!d.timing_note.empty()) o << "<p>" << html_escape(d.timing_note) << "</p>\n";

  if (!d.front_svg.empty()) {
    o << "<h2>Quality against time</h2>\n<div class=\"graph\">" << inline_svg(d.front_svg) << "</div>\n";
    if (!d.front_note.empty()) o << "<p>" << html_escape(d.front_note) << "</p>\n";
  }

  for (std::size_t i = 0; i < d.members.size(); ++i) {
    o << "<h2>Graph of member " << i + 1 << "</h2>\n";
    if (!d.members[i].svg.empty())
      o << "<div class=\"graph\">" << inline_svg(d.members[i].svg) << "</div>\n";
    else
      o << "<p class=\"note\">No graph: " << html_escape(d.members[i].svg_problem) << "</p>\n";
  }
  if (d.members.empty()) {
    o << "<h2>Graph</h2>\n";
    if (!d.svg.empty())
      o << "<div class=\"graph\">" << inline_svg(d.svg) << "</div>\n";
    else
      o << "<p class=\"note\">No graph: " << html_escape(d.svg_problem) << "</p>\n";
  }

  if (!d.overlays.empty()) {
    o << "<h2>Detections</h2>\n<div class=\"overlays\">\n";
    for (const auto& [name, picture] : d.overlays)
      o << "<figure><img alt=\"" << html_escape(name) << "\" src=\"" << jpeg_data_uri(picture) << "\"><figcaption>"
        << html_escape(name) << "</figcaption></figure>\n";
    o << "</div>\n";
  }

  o << "<h2>Code</h2>\n";
  for (const auto& [name, text] : d.code)
    o << "<h3>" << html_escape(name) << "</h3>\n<pre>" << html_escape(text) << "</pre>\n";
  o << "</body></html>\n";
  return o.str();
}

}  // namespace cgpip::codegen
