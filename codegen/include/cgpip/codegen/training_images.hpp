#pragma once
// Which images a detector was trained and validated on, recorded in best.json's meta so that
// `cgpip export best.json` can prune against the same training images later:
//
//   "dataset_root": "/abs/path/weizmann_horse",
//   "images": {"kind": "mask", "size": [320, 240] or null,
//              "train": ["images/horse001.png", ...], "validation": ["images/horse002.png", ...]}
//
// Paths are relative to the root; "size" is the size the frames were resized to (null when they differ,
// i.e. were not resized). Everything here is determined by the dataset and the load options, so the same
// run gives the same best.json byte for byte.

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "cgpip/datasets/dataset.hpp"

namespace cgpip::codegen {

// The "dataset_root" and "images" members for best.json's meta.
nlohmann::json training_images_meta(const Dataset& dataset);

// The training and validation images named in meta, loaded from `root` (default: meta's dataset_root).
// Without an "images" record, the folder `root` is loaded as `cgpip train` would by default (half of the
// images held out unless it has validation/). Throws DatasetError naming the missing file or folder; returns
// nullopt when meta names no dataset root and none is given.
std::optional<Dataset> load_training_images(const nlohmann::json& meta,
                                            const std::optional<std::filesystem::path>& root);

}  // namespace cgpip::codegen
