#include "cgpip/datasets/dataset_writer.hpp"

#include <system_error>

#include <opencv2/imgcodecs.hpp>

namespace cgpip {

namespace fs = std::filesystem;

namespace {

void remove_owned(const fs::path& folder, const std::string& prefix) {
  std::error_code ec;
  if (prefix.empty() || !fs::is_directory(folder, ec)) return;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind(prefix, 0) == 0 && entry.path().extension() == ".png") {
      fs::remove(entry.path());
    }
  }
}

void make_folder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw DatasetError(folder.string() + ": cannot create the folder (" + ec.message() + ")");
}

void write_png(const fs::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw DatasetError(file.string() + ": cannot write PNG (" + e.what() + ")");
  }
  if (!ok) throw DatasetError(file.string() + ": cannot write PNG");
}

}  // namespace

DatasetWriter::DatasetWriter(fs::path root, DatasetWriterOptions options)
    : root_(std::move(root)), options_(std::move(options)) {
  const char* targets = target_folder(options_.kind);
  for (const DatasetPart part : {DatasetPart::train, DatasetPart::validation}) {
    const fs::path base = part_root(root_, part);
    for (const char* sub : {kImagesFolder, targets}) {
      remove_owned(base / sub, options_.owned_prefix);
      if (part == DatasetPart::train || options_.validation) make_folder(base / sub);
    }
  }
  if (!options_.validation && !options_.owned_prefix.empty()) {
    // Folders that held only our own files go, so the set reads as one without validation.
    std::error_code ec;
    const fs::path validation = part_root(root_, DatasetPart::validation);
    for (const char* sub : {kImagesFolder, targets}) fs::remove(validation / sub, ec);
    fs::remove(validation, ec);
  }
}

fs::path DatasetWriter::write(DatasetPart part, const std::string& stem, const cv::Mat& image, const cv::Mat& target) {
  if (part == DatasetPart::validation && !options_.validation) {
    throw DatasetError(root_.string() + ": this writer was made without a validation set (" + stem + ")");
  }
  const fs::path base = part_root(root_, part);
  const fs::path image_file = base / kImagesFolder / (stem + ".png");
  write_png(image_file, image);
  cv::Mat stored = target;
  if (target.depth() != CV_8U) target.convertTo(stored, CV_8U);
  write_png(base / target_folder(options_.kind) / (stem + ".png"), stored);
  ++written_;
  return image_file;
}

}  // namespace cgpip
