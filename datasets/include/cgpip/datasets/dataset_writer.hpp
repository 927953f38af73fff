#pragma once
// Writes a dataset folder that load_dataset reads back: the one writer behind the demo scenes, the fake
// robot's ground truth, the bridge's recorder and `cgpip results`.

#include <cstddef>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/dataset_layout.hpp"

namespace cgpip {

struct DatasetWriterOptions {
  TargetKind kind = TargetKind::mask;
  // Make validation/images and validation/masks as well. Without it an existing validation/ folder is left
  // alone except for the files `owned_prefix` claims, since a stale one would be read as this set's validation.
  bool validation = true;
  // Names this writer owns, e.g. "scene_". When set, PNG files with this prefix that an earlier write left are
  // removed first, so writing fewer samples leaves no stale ones behind; nobody else's files are touched.
  std::string owned_prefix;
};

class DatasetWriter {
 public:
  // Creates the folders (training, and validation when asked). Throws DatasetError naming a folder it cannot make.
  explicit DatasetWriter(std::filesystem::path root, DatasetWriterOptions options = {});

  // Writes <part root>/images/<stem>.png and its mask (0/255, CV_8UC1) or target (any depth; stored as 8 bit).
  // Returns the image's path. Throws DatasetError naming the file it could not write.
  std::filesystem::path write(DatasetPart part, const std::string& stem, const cv::Mat& image, const cv::Mat& target);

  const std::filesystem::path& root() const { return root_; }
  std::size_t written() const { return written_; }

 private:
  std::filesystem::path root_;
  DatasetWriterOptions options_;
  std::size_t written_ = 0;
};

}  // namespace cgpip
