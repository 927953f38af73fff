#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/dataset_layout.hpp"
#include "cgpip/datasets/split.hpp"
#include "image_io.hpp"

#include "cgpip/instances/instance_labels_file.hpp"

#include <algorithm>
#include <map>
#include <system_error>

namespace cgpip {
namespace {

namespace fs = std::filesystem;

struct Layout {
  fs::path images, targets;
  fs::path labels;  // empty without a labels16/ folder
  TargetKind kind = TargetKind::mask;
};

struct Pair {
  std::string stem;
  fs::path image, target;
  fs::path labels;  // empty when the image has no instance labels
};

bool is_folder(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

Layout find_layout(const fs::path& dir, std::vector<std::string>& warnings) {
  Layout layout;
  layout.images = dir / kImagesFolder;
  if (!is_folder(layout.images)) throw DatasetError(layout.images.string() + ": no images/ folder in the dataset");
  const bool masks = is_folder(dir / kMasksFolder), targets = is_folder(dir / kTargetsFolder);
  if (!masks && !targets) throw DatasetError(dir.string() + ": no masks/ or targets/ folder beside images/");
  if (masks && targets) {
    warnings.push_back(dir.string() + ": has both masks/ and targets/; using masks/ (binary classification)");
  }
  layout.kind = masks ? TargetKind::mask : TargetKind::image;
  layout.targets = dir / target_folder(layout.kind);
  if (layout.kind == TargetKind::mask && is_folder(dir / kInstanceLabelsFolder))
    layout.labels = dir / kInstanceLabelsFolder;
  return layout;
}

std::vector<Pair> pair_files(const Layout& layout, const std::string& prefix, std::vector<std::string>& warnings) {
  const auto images = image_files_by_stem(layout.images, prefix);
  const auto targets = image_files_by_stem(layout.targets, prefix);
  const char* what = layout.kind == TargetKind::mask ? "mask" : "target image";
  if (images.empty()) {
    std::string others;
    if (!prefix.empty()) try {
        // What the folder has instead, first and last by name, so that a wrong --prefix is put right at once.
        const auto all = image_files_by_stem(layout.images, "");
        if (all.size() == 1) others = "; it has one image, " + all.begin()->second.filename().string();
        if (all.size() > 1)
          others = "; it has " + std::to_string(all.size()) + " images, from " +
                   all.begin()->second.filename().string() + " to " + all.rbegin()->second.filename().string();
      } catch (const DatasetError&) {
        // Too many to list: the error stays the one about the prefix.
      }
    throw DatasetError(layout.images.string() + ": no images" +
                       (prefix.empty() ? std::string() : " whose name starts with \"" + prefix + "\"") +
                       " (.png .jpg .jpeg .bmp .tif .tiff)" + others);
  }
  std::vector<Pair> pairs;
  for (const auto& [stem, image] : images) {
    const auto target = targets.find(stem);
    if (target == targets.end()) {
      throw DatasetError(image.string() + ": no " + what + " with the same name in " + layout.targets.string());
    }
    fs::path labels;
    if (!layout.labels.empty()) {
      std::error_code ec;
      labels = layout.labels / (stem + ".png");
      if (!fs::is_regular_file(labels, ec)) {
        warnings.push_back(image.string() + ": no instance labels " + labels.string() +
                           "; the AP50 fitness cannot use it");
        labels.clear();
      }
    }
    pairs.push_back({stem, image, target->second, labels});
  }
  for (const auto& [stem, target] : targets) {
    if (!images.contains(stem)) warnings.push_back(target.string() + ": " + what + " without an image; ignored");
  }
  return pairs;
}

// What the dataset has loaded so far, training and validation together, against the bounds of dataset.hpp.
struct LoadedSoFar {
  std::size_t images = 0;
  std::uint64_t pixels = 0;
};

std::vector<Sample> load_pairs(const std::vector<Pair>& pairs, const std::vector<std::size_t>& indices, TargetKind kind,
                               const LoadOptions& options, std::vector<std::string>& warnings, LoadedSoFar& loaded) {
  std::vector<Sample> samples;
  for (std::size_t index : indices) {
    const Pair& pair = pairs[index];
    const std::size_t max_images = std::min(options.max_images, kMaxDatasetImages);
    if (loaded.images == max_images)
      throw DatasetError(pair.image.string() + ": the dataset would hold more than " + std::to_string(max_images) +
                         " images; cgpip trains on 5 to 20 (--train-count and --validation-count take fewer)");
    samples.push_back(load_sample(pair.image, &pair.target, kind, options.resize, &warnings));
    ++loaded.images;
    loaded.pixels += samples.back().target.total();
    const std::uint64_t max_pixels = std::min(options.max_pixels, kMaxDatasetPixels);
    if (loaded.pixels > max_pixels)
      throw DatasetError(pair.image.string() + ": the dataset's " + std::to_string(loaded.images) +
                         " images so far hold more than " + std::to_string(max_pixels) +
                         " pixels in all; --resize makes them smaller, --train-count and --validation-count fewer");
    if (!pair.labels.empty()) {
      try {
        samples.back().instances = instances::read_instance_labels(pair.labels, samples.back().target.size());
      } catch (const std::exception& e) {
        throw DatasetError(e.what());
      }
    }
  }
  return samples;
}

void check_plane_counts(const Dataset& dataset) {
  const Sample* first = nullptr;
  for (const auto* set : {&dataset.train, &dataset.validation}) {
    for (const Sample& sample : *set) {
      if (!first) first = &sample;
      if (sample.planes.size() != first->planes.size()) {
        throw DatasetError(sample.image_path.string() + ": gives " + std::to_string(sample.planes.size()) +
                           " input planes but " + first->image_path.string() + " gives " +
                           std::to_string(first->planes.size()) + "; every image of a dataset needs the same number");
      }
    }
  }
}

std::string folder_name(const fs::path& dir) {
  const fs::path normal = dir.lexically_normal();
  return normal.has_filename() ? normal.filename().string() : normal.parent_path().filename().string();
}

}  // namespace

std::map<std::string, fs::path> image_files_by_stem(const fs::path& folder, const std::string& prefix) {
  std::map<std::string, fs::path> files;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw DatasetError(folder.string() + ": cannot list folder: " + ec.message());
  for (const fs::directory_entry& entry : it) {
    const fs::path& path = entry.path();
    const std::string stem = path.stem().string();
    if (stem.empty() || stem.front() == '.' || !detail::has_image_extension(path)) continue;
    if (stem.compare(0, prefix.size(), prefix) != 0) continue;
    if (!entry.is_regular_file(ec)) continue;
    if (files.size() == kMaxFolderImages)
      throw DatasetError(folder.string() + ": more than " + std::to_string(kMaxFolderImages) +
                         " images; cgpip trains on 5 to 20 (--prefix keeps only some)");
    const auto [where, inserted] = files.emplace(stem, path);
    if (!inserted) {
      throw DatasetError(path.string() + ": same name as " + where->second.string() + "; which one is meant?");
    }
  }
  return files;
}

std::size_t Dataset::plane_count() const {
  if (!train.empty()) return train.front().planes.size();
  return validation.empty() ? 0 : validation.front().planes.size();
}

Dataset load_dataset(const fs::path& dir, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw DatasetError(dir.string() + ": dataset folder does not exist");
  if (!is_folder(dir)) throw DatasetError(dir.string() + ": not a folder");
  Dataset dataset;
  dataset.name = folder_name(dir);
  dataset.root = dir;
  const Layout layout = find_layout(dir, dataset.warnings);
  dataset.kind = layout.kind;
  const std::vector<Pair> pairs = pair_files(layout, options.name_prefix, dataset.warnings);

  const fs::path validation_dir = part_root(dir, DatasetPart::validation);
  const std::size_t validation_count = options.validation_half ? pairs.size() / 2 : options.validation_count;
  LoadedSoFar loaded;
  if (is_folder(validation_dir)) {
    const Layout validation = find_layout(validation_dir, dataset.warnings);
    if (validation.kind != layout.kind) {
      throw DatasetError(validation.targets.string() + ": validation uses " + validation.targets.filename().string() +
                         "/ but training uses " + layout.targets.filename().string() + "/");
    }
    const std::vector<Pair> validation_pairs = pair_files(validation, options.name_prefix, dataset.warnings);
    const SplitIndices train = split_indices(pairs.size(), options.train_count, 0);
    std::vector<std::size_t> all(validation_pairs.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    dataset.train = load_pairs(pairs, train.train, layout.kind, options, dataset.warnings, loaded);
    dataset.validation = load_pairs(validation_pairs, all, layout.kind, options, dataset.warnings, loaded);
  } else {
    const SplitIndices split = split_indices(pairs.size(), options.train_count, validation_count);
    dataset.train = load_pairs(pairs, split.train, layout.kind, options, dataset.warnings, loaded);
    dataset.validation = load_pairs(pairs, split.validation, layout.kind, options, dataset.warnings, loaded);
  }
  const std::size_t asked = options.train_count + (is_folder(validation_dir) ? 0 : validation_count);
  if (options.train_count > 0 && asked > pairs.size()) {
    dataset.warnings.push_back(layout.images.string() + ": asked for " + std::to_string(asked) +
                               " images but it holds " + std::to_string(pairs.size()) + "; using " +
                               std::to_string(dataset.train.size()) + " for training and " +
                               std::to_string(dataset.validation.size()) + " for validation");
  }
  if (dataset.train.empty()) {
    throw DatasetError(layout.images.string() + ": no image left for training (" + std::to_string(pairs.size()) +
                       " images, validation_count " + std::to_string(validation_count) + ")");
  }
  check_plane_counts(dataset);
  return dataset;
}

}  // namespace cgpip
