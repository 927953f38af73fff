#pragma once
// A compiled filter plugin (plugin_abi.h), loaded with dlopen: its ABI version and entry points are checked when
// it is loaded, it runs on cv::Mat frames or planes, and it is unloaded when the last Plugin owning it goes away.
//
// Loading checks only that the library is a well-formed cgpip plugin. Whether it computes what the export's
// genome computes is verify_plugin.hpp's job: a plugin is verified before it is used.
//
// glibc's dlopen returns the library already loaded under the same path, so a plugin rebuilt in place is seen
// only once every Plugin holding the old one is gone.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/deploy/errors.hpp"
#include "cgpip/deploy/plugin_abi.h"

namespace cgpip::deploy {

class Plugin {
 public:
  // Throws PluginLoadError: no such file, dlopen fails (the message is dlerror's), no cgpip_plugin symbol, a null
  // table, a missing name or entry point; PluginAbiError: another ABI version, a table too short for this version.
  static Plugin load(const std::filesystem::path& library);

  // Copies share the loaded library, which is unloaded with the last copy. Moving copies too (no move members
  // are declared), so a moved-from Plugin stays usable instead of pointing into an unloaded library.
  Plugin(const Plugin&) = default;
  Plugin& operator=(const Plugin&) = default;

  const std::filesystem::path& path() const { return path_; }
  std::string name() const { return table_->name; }
  std::string built_by() const { return table_->built_by ? table_->built_by : ""; }
  unsigned abi_version() const { return table_->abi_version; }
  int plane_count() const { return table_->plane_count; }
  unsigned used_planes() const { return table_->used_planes; }
  bool takes_frames() const { return table_->plane_count == 7; }
  bool binary() const { return table_->binary != 0; }
  bool inverted() const { return table_->inverted != 0; }
  double threshold() const { return table_->threshold; }
  // CGPIP_PLUGIN_ENDPOINT_*, as the table has it: a value this build does not know is verify_plugin's to name.
  int endpoint() const { return table_->endpoint; }
  int block_radius() const { return table_->block_radius; }
  int offset() const { return table_->offset; }
  const cgpip_plugin_v2& table() const { return *table_; }

  // The mask (or filtered image), CV_8UC1, of an 8-bit frame: CV_8UC3 BGR, CV_8UC1 grey or CV_8UC4 BGRA, any
  // row stride. Throws PluginRunError for another type, an empty frame, a plugin that does not take frames, or
  // when the filter fails.
  cv::Mat run(const cv::Mat& frame) const;
  // The same from plane_count() CV_32FC1 planes of one size (planes it does not read may be empty).
  cv::Mat run_planes(const std::vector<cv::Mat>& planes) const;

 private:
  Plugin(std::filesystem::path path, std::shared_ptr<void> handle, const cgpip_plugin_v2* table)
      : path_(std::move(path)), handle_(std::move(handle)), table_(table) {}

  std::filesystem::path path_;
  std::shared_ptr<void> handle_;  // dlclose'd by its deleter; table_ points into the library
  const cgpip_plugin_v2* table_ = nullptr;
};

}  // namespace cgpip::deploy
