#pragma once
// The folder names of a dataset, spelled once for the reader (load_dataset) and the writer (DatasetWriter).
//
//   <root>/images/<stem>.<ext>      <root>/masks/<stem>.<ext>  (or targets/ for image filtering)
//   <root>/validation/images/...    <root>/validation/masks/...
//   <root>/labels16/<stem>.png      optional: instance labels (16-bit, 0 background), as the DSB2018 sample has them

#include <filesystem>

#include "cgpip/datasets/dataset.hpp"

namespace cgpip {

inline constexpr const char* kImagesFolder = "images";
inline constexpr const char* kMasksFolder = "masks";
inline constexpr const char* kTargetsFolder = "targets";
inline constexpr const char* kValidationFolder = "validation";
inline constexpr const char* kInstanceLabelsFolder = "labels16";

enum class DatasetPart { train, validation };

// masks/ for TargetKind::mask, targets/ for TargetKind::image.
inline const char* target_folder(TargetKind kind) { return kind == TargetKind::mask ? kMasksFolder : kTargetsFolder; }

// The folder that holds a part's images/ and masks/: the root itself for training, root/validation otherwise.
inline std::filesystem::path part_root(const std::filesystem::path& root, DatasetPart part) {
  return part == DatasetPart::train ? root : root / kValidationFolder;
}

}  // namespace cgpip
