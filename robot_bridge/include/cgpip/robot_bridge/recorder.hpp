#pragma once
// --record DIR (thesis 5.3.3, learning from interaction): camera frames and the filter's current mask, saved as
// a cgpip dataset folder (DIR/images/NAME.png, DIR/masks/NAME.png with the same names), so that
// `cgpip submit DIR --seed-from JOB` retrains the detector on what the robot saw while acting. One filter's
// masks per folder: DIR/<filter>/ when the bridge runs several filters.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "cgpip/datasets/dataset_writer.hpp"

namespace cgpip::robot_bridge {

class Recorder {
 public:
  // min_interval: s between two saved frames per filter (consecutive frames add little).
  Recorder(std::filesystem::path dir, double min_interval = 1.0);
  // Saves the frame and mask if min_interval has passed for this folder; returns whether it saved.
  bool record(const std::string& folder, const std::string& eye, const cv::Mat& frame, const cv::Mat& mask, double now);
  std::size_t saved() const { return saved_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  double min_interval_;
  std::size_t saved_ = 0;
  std::map<std::string, double> last_;
  std::map<std::string, DatasetWriter> writers_;  // one per folder, made at its first frame
};

}  // namespace cgpip::robot_bridge
