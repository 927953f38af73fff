#include "cgpip/codegen/training_images.hpp"

#include <algorithm>
#include <cctype>

namespace cgpip::codegen {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

json relative_paths(const std::vector<Sample>& samples, const fs::path& root) {
  json list = json::array();
  for (const Sample& s : samples)
    list.push_back(fs::absolute(s.image_path).lexically_normal().lexically_relative(root).generic_string());
  return list;
}

// The mask or target of an image: the file with the same stem in the sibling masks/ or targets/ folder.
fs::path target_of(const fs::path& image, TargetKind kind) {
  const fs::path dir = image.parent_path().parent_path() / (kind == TargetKind::mask ? "masks" : "targets");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().stem() == image.stem() && is_image_file(e.path())) return e.path();
  throw DatasetError(image.string() + ": no " + (kind == TargetKind::mask ? "mask" : "target") + " with this name in " +
                     dir.string());
}

std::vector<Sample> load_list(const json& list, const fs::path& root, TargetKind kind,
                              const std::optional<cv::Size>& size, std::vector<std::string>& warnings,
                              const std::string& field) {
  if (!list.is_array()) throw DatasetError("best.json: meta.images." + field + ": expected a list of image paths");
  std::vector<Sample> samples;
  for (const json& entry : list) {
    if (!entry.is_string())
      throw DatasetError("best.json: meta.images." + field +
                         ": expected image paths, got a value that is not a string");
    const fs::path image = root / entry.get<std::string>();
    if (!fs::is_regular_file(image))
      throw DatasetError(image.string() + ": the image this detector was trained with is missing");
    const fs::path target = target_of(image, kind);
    samples.push_back(load_sample(image, &target, kind, size, &warnings));
  }
  return samples;
}

}  // namespace

json training_images_meta(const Dataset& d) {
  const fs::path root = fs::absolute(d.root).lexically_normal();
  std::optional<cv::Size> size;
  bool same = true;
  for (const auto* set : {&d.train, &d.validation})
    for (const Sample& s : *set) {
      if (!size) size = s.frame.size();
      same = same && s.frame.size() == *size;
    }
  json images = {{"kind", d.kind == TargetKind::mask ? "mask" : "image"},
                 {"size", size && same ? json::array({size->width, size->height}) : json(nullptr)},
                 {"train", relative_paths(d.train, root)},
                 {"validation", relative_paths(d.validation, root)}};
  return {{"dataset_root", root.generic_string()}, {"images", std::move(images)}};
}

std::optional<Dataset> load_training_images(const json& meta, const std::optional<fs::path>& root_option) {
  fs::path root;
  if (root_option) {
    root = *root_option;
  } else if (meta.contains("dataset_root") && meta["dataset_root"].is_string()) {
    root = meta["dataset_root"].get<std::string>();
  } else {
    return std::nullopt;
  }
  if (!fs::is_directory(root)) throw DatasetError(root.string() + ": the dataset folder does not exist");
  const auto images = meta.find("images");
  if (images == meta.end() || !images->is_object()) {
    LoadOptions load;
    load.validation_half = true;  // as `cgpip train` split it
    return load_dataset(root, load);
  }
  Dataset d;
  d.root = root;
  d.name = root.filename().string();
  d.kind = images->value("kind", std::string("mask")) == "image" ? TargetKind::image : TargetKind::mask;
  std::optional<cv::Size> size;
  if (const auto s = images->find("size"); s != images->end() && s->is_array() && s->size() == 2)
    size = cv::Size((*s)[0].get<int>(), (*s)[1].get<int>());
  d.train = load_list(images->value("train", json::array()), root, d.kind, size, d.warnings, "train");
  d.validation = load_list(images->value("validation", json::array()), root, d.kind, size, d.warnings, "validation");
  if (d.train.empty()) throw DatasetError("best.json: meta.images.train: no training images listed");
  return d;
}

}  // namespace cgpip::codegen
