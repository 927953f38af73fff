#pragma once
// Checking a plugin against the interpreter before it is used: the export's detector (the file export.json names
// as "detector", pruned.json), its genome decoded and run by genome/'s interpreter on the same frames and its
// output made a mask (or not) as the detector says, must give the very same pixels as the plugin. That file is the
// reference because it is the detector the export's code was generated from; best.json (which its
// meta.exported_from names) is the unpruned program, which may differ from the pruned one in pixels that do not
// change its fitness.
//
// Colour programs (7 planes) run on the frame itself, so the plugin's own plane conversion is checked too.
// Programs of other plane counts (multi-page inputs) run on planes made from the frame: plane k is colour plane
// k mod 7; plugin and interpreter get the same planes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/deploy/build_plugin.hpp"
#include "cgpip/deploy/plugin.hpp"
#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/genome/vote.hpp"

namespace cgpip::deploy {

// What an exported genome computes, by the interpreter.
struct Reference {
  std::string source;               // where the detector came from, for messages
  Vote detector;                    // one detector, or a vote of several (genome/vote.hpp)
  std::vector<Phenotype> programs;  // decode(detector)
  const Phenotype& program() const { return programs.front(); }
  bool binary() const { return detector.binary(); }

  // The planes of a frame as this program reads them (see above).
  std::vector<cv::Mat> planes_of(const cv::Mat& frame) const;
  // CV_8UC1: the mask (255 object) or the saturated output.
  cv::Mat run_planes(const std::vector<cv::Mat>& planes) const;
  cv::Mat run(const cv::Mat& frame) const { return run_planes(planes_of(frame)); }
};

// Throws ExportError when the detector file is unreadable or invalid (the message names the file and field).
Reference load_reference(const std::filesystem::path& detector_file);
Reference make_reference(const Vote& detector, std::string source);
inline Reference make_reference(const Detector& detector, std::string source) {
  return make_reference(Vote::of(detector), std::move(source));
}

struct SampleFrame {
  std::string name;
  cv::Mat frame;  // 8-bit, 1 or 3 channels
};

// Demo scenes 100, 101, ... (beyond the default training and validation scenes), BGR at `size`.
std::vector<SampleFrame> demo_sample_frames(std::size_t count, cv::Size size = {320, 240});
// An image file, brought to 8 bit (to_8bit_frame); throws SampleFrameError when it cannot be read.
SampleFrame load_sample_frame(const std::filesystem::path& image);

struct FrameCheck {
  std::string name;
  cv::Size size;
  std::int64_t differing = 0;                 // pixels where plugin and interpreter differ
  cv::Point first{-1, -1};                    // the first of them in row order
  int plugin_value = 0, reference_value = 0;  // at `first`
  cv::Rect bounds;                            // the box around all of them
  std::string error;                          // the plugin failed on this frame
};

struct Verification {
  std::string plugin, reference;  // names for messages: the library, the genome file
  std::vector<FrameCheck> frames;
  std::vector<std::string> problems;  // what the plugin reports about itself that the genome contradicts
  bool passed() const;
  std::int64_t differing() const;
  // One line when passed; otherwise every problem and every differing frame, each with where.
  std::string message() const;
};

// Runs both on every frame and compares every pixel; also compares the plugin's plane count, kind, polarity
// and endpoint (its kind, and the threshold or the adaptive block radius and offset) with the detector's. Throws
// SampleFrameError for no frames.
Verification verify_plugin(const Plugin& plugin, const Reference& reference, const std::vector<SampleFrame>& frames);

// Throws VerificationError (with message()) unless the verification passed.
class VerificationError : public DeployError {
 public:
  explicit VerificationError(const std::string& message) : DeployError(message) {}
};
void require_passed(const Verification& v);

struct FrameTimes {
  double plugin_ms = 0, interpreter_ms = 0;  // medians, whole frame to mask, planes included
  int plugin_runs = 0, interpreter_runs = 0;
};
// Repeats each for about `seconds` (at least 3 runs) and takes the median.
FrameTimes time_per_frame(const Plugin& plugin, const Reference& reference, const cv::Mat& frame, double seconds = 0.3);

}  // namespace cgpip::deploy
