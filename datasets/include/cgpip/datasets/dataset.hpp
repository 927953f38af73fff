#pragma once
// Image/mask folders -> training and validation samples (CGP-IP.md "Images and inputs" and "Fitness").
//
// Folder layout:
//   <dir>/images/<stem>.<ext>          the input images
//   <dir>/masks/<stem>.<ext>           Type B (binary classification): any non-zero pixel is foreground
//   <dir>/targets/<stem>.<ext>         Type A (image filtering), instead of masks/: the wanted output, read as grey
//   <dir>/validation/images, validation/masks (or validation/targets)   optional, same layout
// <ext> is .png .jpg .jpeg .bmp .tif .tiff in any case; an image and its mask are paired by stem, so they may have
// different extensions. Other files (index.csv, README, hidden files) are ignored.
//
// Validation split when there is no validation/ folder and validation_count > 0: see split.hpp.

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cgpip {

enum class TargetKind { mask, image };  // masks/ -> Type B (binary classification); targets/ -> Type A (filtering)

struct Sample {
  std::string name;  // file stem
  std::filesystem::path image_path;
  // The image as read, brought to 8 bit (CV_8UC3 BGR or CV_8UC1; see to_8bit_frame), after the optional resize.
  // For a multi-page TIFF it is the first page.
  cv::Mat frame;
  // CV_32FC1 input planes: 7 colour planes (frame_to_planes), or one grey plane per page of a multi-page TIFF.
  std::vector<cv::Mat> planes;
  // mask: CV_8UC1 with 0/255 (any non-zero pixel of the file is foreground); image: CV_32FC1 grey 0..255.
  // Empty when the sample was loaded without a target.
  cv::Mat target;
  // CV_32SC1 instance labels (0 background, each object its own positive label) from labels16/, at the target's
  // size; empty when the dataset has none. The AP50 fitness (fitness.hpp) scores against them.
  cv::Mat instances;
};

struct Dataset {
  std::string name;  // the folder's name
  std::filesystem::path root;
  TargetKind kind = TargetKind::mask;
  std::vector<Sample> train, validation;
  std::vector<std::string> warnings;  // human-readable, each naming the file or folder concerned
  std::size_t plane_count() const;    // 0 for a dataset without samples
};

// What one dataset may hold, training and validation images together. A dataset people share is untrusted, and
// cgpip trains on 5 to 20 images: the bounds stop a folder from filling the memory long before the search could
// use it. 2^26 pixels (after --resize) is some 200 frames of 640x480, about 2 GiB once split into input planes; it
// is also what the cluster accepts for one job (transport's kMaxJobPixels), so a dataset that loads can be
// submitted. Each file is bounded on its own before it is decoded (image_input/read_image.hpp).
inline constexpr std::size_t kMaxDatasetImages = 1000;
inline constexpr std::size_t kMaxFolderImages = 100000;  // image files listed in one images/ or masks/ folder
inline constexpr std::uint64_t kMaxDatasetPixels = std::uint64_t{1} << 26;

struct LoadOptions {
  std::optional<cv::Size> resize;    // resize frames and Type A targets (INTER_AREA) and masks (INTER_NEAREST)
  std::string name_prefix;           // keep only files whose stem starts with this (e.g. "stain_")
  std::size_t train_count = 0;       // 0 = all
  std::size_t validation_count = 0;  // used only when the folder has no validation/ subfolder
  // With no validation/ subfolder: hold out half of the images name_prefix selects, instead of validation_count
  // (`cgpip train`'s default, and an export's when best.json does not list its images).
  bool validation_half = false;
  // The bounds on what is loaded, training and validation together (above); lower ones only tighten them.
  std::size_t max_images = kMaxDatasetImages;
  std::uint64_t max_pixels = kMaxDatasetPixels;
};

// Every loading failure: the message starts with the offending file or folder and says what is wrong.
class DatasetError : public std::runtime_error {
 public:
  using runtime_error::runtime_error;
};

// Reads a dataset folder. Throws DatasetError for a missing folder, no images/ folder, no masks/ or targets/
// folder, no images, an image without a mask, two files with the same stem, an unreadable or corrupt file, an
// image/mask size mismatch (checked before resizing), samples with different plane counts, an empty training
// set, or more than the bounds above. Masks without an image, non-binary masks and masks without foreground are warnings.
// With a validation/ folder, train_count keeps the first images by name and validation/ is used whole.
Dataset load_dataset(const std::filesystem::path& dir, const LoadOptions& options = {});

// The image files of a folder (the extensions above, any case) whose stem starts with `prefix`, by stem, as
// load_dataset pairs images with masks. Throws DatasetError when the folder cannot be listed, holds two files of
// one stem (which one is meant?) or more than kMaxFolderImages.
std::map<std::string, std::filesystem::path> image_files_by_stem(const std::filesystem::path& folder,
                                                                 const std::string& prefix = "");

// Reads one image and (when target is not null) its mask or target image. Throws DatasetError as above.
// Mask warnings go to *warnings when it is given.
Sample load_sample(const std::filesystem::path& image, const std::filesystem::path* target, TargetKind kind,
                   const std::optional<cv::Size>& resize, std::vector<std::string>* warnings = nullptr);

}  // namespace cgpip
