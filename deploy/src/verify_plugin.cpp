#include "cgpip/deploy/verify_plugin.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/image_input/read_image.hpp"

namespace cgpip::deploy {

namespace fs = std::filesystem;

namespace {

// The shortest decimal that reads back as the same double, as the generated code prints thresholds.
std::string exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Threshold equality as the filter uses it: bit for bit (NaN equals NaN, the compiled code would keep it).
bool same_double(double a, double b) { return a == b || (a != a && b != b); }

static_assert(CGPIP_PLUGIN_ENDPOINT_THRESHOLD == static_cast<int>(EndpointKind::global_threshold) &&
                  CGPIP_PLUGIN_ENDPOINT_OTSU == static_cast<int>(EndpointKind::otsu) &&
                  CGPIP_PLUGIN_ENDPOINT_ADAPTIVE == static_cast<int>(EndpointKind::adaptive),
              "plugin_abi.h numbers the endpoints as EndpointKind does");

// As genome files and export.json name it.
std::string endpoint_name(int endpoint) {
  if (endpoint == CGPIP_PLUGIN_ENDPOINT_VOTE) return "a vote";
  if (endpoint < 0 || endpoint >= kEndpointKindCount) return "unknown (" + std::to_string(endpoint) + ")";
  return std::string(to_string(static_cast<EndpointKind>(endpoint)));
}

// The differences between the endpoint the plugin reports and the genome's, each naming what differs.
void compare_endpoints(const Plugin& plugin, const Detector& detector, const Phenotype& p,
                       std::vector<std::string>& problems) {
  const EndpointGenes& e = p.endpoint;
  if (plugin.endpoint() != static_cast<int>(e.kind)) {
    problems.push_back("the plugin's endpoint is " + endpoint_name(plugin.endpoint()) + ", the genome's " +
                       endpoint_name(static_cast<int>(e.kind)));
  } else if (e.kind == EndpointKind::global_threshold) {
    if (!same_double(plugin.threshold(), p.threshold))
      problems.push_back("the plugin's threshold is " + exact(plugin.threshold()) + ", the genome's " +
                         exact(p.threshold));
  } else if (e.kind == EndpointKind::adaptive) {
    if (plugin.block_radius() != e.block_radius)
      problems.push_back("the plugin's adaptive endpoint has block radius " + std::to_string(plugin.block_radius()) +
                         ", the genome's " + std::to_string(e.block_radius));
    if (plugin.offset() != e.offset)
      problems.push_back("the plugin's adaptive endpoint has offset " + std::to_string(plugin.offset()) +
                         ", the genome's " + std::to_string(e.offset));
  }
  if (plugin.inverted() != detector.inverted)
    problems.push_back("the plugin's " + endpoint_name(plugin.endpoint()) + " mask is " +
                       (plugin.inverted() ? "inverted" : "not inverted") + ", the detector's " +
                       (detector.inverted ? "inverted" : "not inverted"));
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

FrameCheck compare(const std::string& name, const cv::Mat& plugin, const cv::Mat& reference) {
  FrameCheck c;
  c.name = name;
  c.size = reference.size();
  if (plugin.size() != reference.size() || plugin.type() != reference.type()) {
    c.error = "the plugin returned " + cv::typeToString(plugin.type()) + " " + size_text(plugin.size()) +
              ", the interpreter " + cv::typeToString(reference.type()) + " " + size_text(reference.size());
    c.differing = static_cast<std::int64_t>(reference.total());
    return c;
  }
  cv::Mat diff;
  cv::compare(plugin, reference, diff, cv::CMP_NE);
  c.differing = cv::countNonZero(diff);
  if (c.differing == 0) return c;
  std::vector<cv::Point> where;
  cv::findNonZero(diff, where);
  c.first = where.front();  // findNonZero scans in row order
  c.bounds = cv::boundingRect(where);
  c.plugin_value = plugin.at<unsigned char>(c.first);
  c.reference_value = reference.at<unsigned char>(c.first);
  return c;
}

template <class F>
double median_ms(F&& run, double seconds, int& runs) {
  using clock = std::chrono::steady_clock;
  std::vector<double> ms;
  const auto start = clock::now();
  while (ms.size() < 3 || (std::chrono::duration<double>(clock::now() - start).count() < seconds && ms.size() < 1000)) {
    const auto t0 = clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
  }
  runs = static_cast<int>(ms.size());
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

std::vector<cv::Mat> Reference::planes_of(const cv::Mat& frame) const {
  std::vector<cv::Mat> colour = frame_to_planes(frame);
  if (program().input_count == kColourPlanes) return colour;
  std::vector<cv::Mat> planes;
  for (int k = 0; k < program().input_count; ++k) planes.push_back(colour[static_cast<std::size_t>(k % kColourPlanes)]);
  return planes;
}

cv::Mat Reference::run_planes(const std::vector<cv::Mat>& planes) const {
  return vote_result(detector, programs, planes);
}

Reference make_reference(const Vote& detector, std::string source) {
  if (const std::string problem = validate(detector); !problem.empty()) throw ExportError(source + ": " + problem);
  Reference r;
  r.source = std::move(source);
  r.detector = detector;
  r.programs = decode(detector);
  return r;
}

Reference load_reference(const fs::path& detector_file) {
  try {
    return make_reference(load_vote(detector_file).vote, detector_file.string());
  } catch (const DeployError&) {
    throw;
  } catch (const std::exception& e) {
    // load_detector's messages start with the file name already.
    throw ExportError(e.what());
  }
}

std::vector<SampleFrame> demo_sample_frames(std::size_t count, cv::Size size) {
  std::vector<SampleFrame> frames;
  DemoSceneOptions o;
  o.size = size;
  for (std::size_t i = 0; i < count; ++i)
    frames.push_back({"demo scene " + std::to_string(100 + i), render_demo_scene(100 + i, o).frame});
  return frames;
}

SampleFrame load_sample_frame(const fs::path& image) {
  try {
    return {image.filename().string(), to_8bit_frame(image_input::read_image_file(image, cv::IMREAD_UNCHANGED))};
  } catch (const std::exception& e) {
    throw SampleFrameError(image.string() + ": " + e.what());
  }
}

bool Verification::passed() const {
  return problems.empty() && !frames.empty() && std::all_of(frames.begin(), frames.end(), [](const FrameCheck& f) {
           return f.differing == 0 && f.error.empty();
         });
}

std::int64_t Verification::differing() const {
  std::int64_t n = 0;
  for (const FrameCheck& f : frames) n += f.differing;
  return n;
}

std::string Verification::message() const {
  std::ostringstream o;
  std::int64_t pixels = 0;
  for (const FrameCheck& f : frames) pixels += static_cast<std::int64_t>(f.size.area());
  if (passed()) {
    o << plugin << " matches the interpreter running " << reference << " on all " << pixels << " pixels of "
      << frames.size() << (frames.size() == 1 ? " frame" : " frames");
    return o.str();
  }
  o << "plugin refused: " << plugin << " does not compute what " << reference << " computes";
  for (const std::string& p : problems) o << "\n  " << p;
  for (const FrameCheck& f : frames) {
    if (!f.error.empty()) {
      o << "\n  " << f.name << " (" << size_text(f.size) << "): " << f.error;
    } else if (f.differing > 0) {
      char pct[32];
      std::snprintf(pct, sizeof pct, "%.2f",
                    100.0 * static_cast<double>(f.differing) / static_cast<double>(f.size.area()));
      o << "\n  " << f.name << " (" << size_text(f.size) << "): " << f.differing << " of " << f.size.area()
        << " pixels differ (" << pct << "%), first at x=" << f.first.x << " y=" << f.first.y << " (plugin "
        << f.plugin_value << ", interpreter " << f.reference_value << "), all within x " << f.bounds.x << ".."
        << f.bounds.x + f.bounds.width - 1 << ", y " << f.bounds.y << ".." << f.bounds.y + f.bounds.height - 1;
    } else {
      o << "\n  " << f.name << " (" << size_text(f.size) << "): equal";
    }
  }
  return o.str();
}

Verification verify_plugin(const Plugin& plugin, const Reference& reference, const std::vector<SampleFrame>& frames) {
  if (frames.empty()) throw SampleFrameError("no sample frames to verify " + plugin.path().string() + " on");
  Verification v;
  v.plugin = plugin.path().string() + " (" + plugin.name() + ")";
  v.reference = reference.source;
  const Phenotype& p = reference.program();
  if (plugin.plane_count() != p.input_count)
    v.problems.push_back("the plugin reads " + std::to_string(plugin.plane_count()) + " planes, the genome " +
                         std::to_string(p.input_count));
  if (plugin.binary() != reference.binary())
    v.problems.push_back(std::string("the plugin is ") + (plugin.binary() ? "a detector (mask)" : "a filter (Type A)") +
                         ", the genome " +
                         (reference.binary() ? "a detector (fitness mcc)" : "a filter (fitness mae)"));
  if (plugin.binary() && reference.binary()) {
    if (!reference.detector.single()) {
      if (plugin.endpoint() != CGPIP_PLUGIN_ENDPOINT_VOTE)
        v.problems.push_back("the plugin's endpoint is " + endpoint_name(plugin.endpoint()) + ", but " +
                             reference.source + " is a vote of " + std::to_string(reference.detector.members.size()) +
                             " detectors");
    } else {
      compare_endpoints(plugin, reference.detector.members.front(), p, v.problems);
    }
  }
  // Nothing more can be compared when the plugin cannot even take the genome's planes.
  if (plugin.plane_count() != p.input_count) return v;
  for (const SampleFrame& s : frames) {
    const cv::Mat expected = reference.run(s.frame);
    cv::Mat got;
    try {
      got = plugin.takes_frames() ? plugin.run(s.frame) : plugin.run_planes(reference.planes_of(s.frame));
    } catch (const PluginRunError& e) {
      FrameCheck c;
      c.name = s.name;
      c.size = s.frame.size();
      c.differing = static_cast<std::int64_t>(s.frame.total());
      c.error = e.what();
      v.frames.push_back(c);
      continue;
    }
    v.frames.push_back(compare(s.name, got, expected));
  }
  return v;
}

void require_passed(const Verification& v) {
  if (!v.passed()) throw VerificationError(v.message());
}

FrameTimes time_per_frame(const Plugin& plugin, const Reference& reference, const cv::Mat& frame, double seconds) {
  FrameTimes t;
  const std::vector<cv::Mat> planes = plugin.takes_frames() ? std::vector<cv::Mat>() : reference.planes_of(frame);
  t.plugin_ms = median_ms([&] { return plugin.takes_frames() ? plugin.run(frame) : plugin.run_planes(planes); },
                          seconds, t.plugin_runs);
  // Both from the same starting point: the frame for colour programs, the planes otherwise.
  t.interpreter_ms =
      median_ms([&] { return plugin.takes_frames() ? reference.run(frame) : reference.run_planes(planes); }, seconds,
                t.interpreter_runs);
  return t;
}

}  // namespace cgpip::deploy
