#pragma once
// Pictures of what a detector finds: binary masks, and overlays with the detection drawn in red over
// the input, as in the thesis' figures.

#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/phenotype.hpp"

namespace cgpip {

// The detector's result for one frame's planes (detector_result: the mask, or for mae the filtered image);
// program is decode(detector.genome), decoded once by the caller for many frames.
cv::Mat detect(const Detector& detector, const Phenotype& program, const std::vector<cv::Mat>& planes);

// Writes DIR/masks/NAME.png and DIR/overlays/NAME.png; the overlay judges the mask against `truth` (found,
// false alarm, missed) when it is given, and shows the mask alone otherwise.
void write_detection(const std::filesystem::path& dir, const std::string& name, const cv::Mat& frame,
                     const cv::Mat& mask, const cv::Mat& truth = cv::Mat());

// One picture of many: the images side by side in rows of `columns`, each scaled to `tile_width` and
// labelled with its name.
cv::Mat contact_sheet(const std::vector<std::pair<std::string, cv::Mat>>& images, int columns = 4,
                      int tile_width = 240);

// Type A: writes DIR/outputs/NAME.png, the output saturated to 8 bit.
void write_filtered(const std::filesystem::path& dir, const std::string& name, const cv::Mat& output);

}  // namespace cgpip
