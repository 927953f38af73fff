#include "cgpip/deploy/plugin.hpp"

#include <dlfcn.h>

#include <mutex>

namespace cgpip::deploy {

namespace fs = std::filesystem;

namespace {

// dlerror() reports the last error of any dl call in the process; serialising our calls keeps each message
// with the call that caused it.
std::mutex& dl_mutex() {
  static std::mutex m;
  return m;
}

std::string dl_error() {
  const char* e = dlerror();
  return e ? e : "unknown error";
}

void check_call(int status, const char* error, const Plugin& p, const char* what) {
  if (status == CGPIP_PLUGIN_OK) return;
  std::string message = p.path().string() + ": " + p.name() + " " + what + " failed";
  message += status == CGPIP_PLUGIN_BAD_ARGUMENT ? " (bad argument)" : "";
  if (error[0]) message += ": " + std::string(error);
  throw PluginRunError(message);
}

}  // namespace

Plugin Plugin::load(const fs::path& library) {
  const std::string where = library.string() + ": ";
  if (!fs::is_regular_file(library)) throw PluginLoadError(where + "no such plugin file");
  std::shared_ptr<void> handle;
  const cgpip_plugin_v2* table = nullptr;
  {
    std::lock_guard lock(dl_mutex());
    dlerror();
    // RTLD_LOCAL: each plugin keeps its own symbols, so two filters with one class name never collide.
    // RTLD_NOW: an unresolved symbol fails here, not in the middle of a frame.
    void* h = dlopen(fs::absolute(library).c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) throw PluginLoadError(where + "cannot load: " + dl_error());
    handle = std::shared_ptr<void>(h, [](void* p) { dlclose(p); });
    dlerror();
    void* entry = dlsym(h, CGPIP_PLUGIN_ENTRY_SYMBOL);
    if (!entry)
      throw PluginLoadError(where + "not a cgpip plugin: it has no " CGPIP_PLUGIN_ENTRY_SYMBOL " symbol (" +
                            dl_error() + ")");
    // A data pointer from dlsym to a function pointer: POSIX guarantees this conversion works.
    table = reinterpret_cast<cgpip_plugin_entry_fn>(entry)();
  }
  if (!table) throw PluginLoadError(where + CGPIP_PLUGIN_ENTRY_SYMBOL "() returned no plugin table");
  if (table->abi_version != CGPIP_PLUGIN_ABI_VERSION)
    throw PluginAbiError(where + "plugin ABI version " + std::to_string(table->abi_version) +
                         ", this cgpip loads version " + std::to_string(CGPIP_PLUGIN_ABI_VERSION) +
                         ": rebuild it with `cgpip deploy`");
  if (table->struct_size < sizeof(cgpip_plugin_v2))
    throw PluginAbiError(where + "plugin table of " + std::to_string(table->struct_size) + " bytes, version " +
                         std::to_string(CGPIP_PLUGIN_ABI_VERSION) + " has " + std::to_string(sizeof(cgpip_plugin_v2)));
  if (!table->name || !table->name[0]) throw PluginLoadError(where + "the plugin table has no name");
  if (!table->run || !table->run_planes) throw PluginLoadError(where + "the plugin table lacks run or run_planes");
  if (table->plane_count < 1 || table->plane_count > 32)
    throw PluginLoadError(where + "the plugin reads " + std::to_string(table->plane_count) + " planes");
  return Plugin(library, std::move(handle), table);
}

cv::Mat Plugin::run(const cv::Mat& frame) const {
  if (!takes_frames())
    throw PluginRunError(name() + " reads " + std::to_string(plane_count()) +
                         " planes, not a colour frame: use run_planes");
  if (frame.empty() || frame.depth() != CV_8U ||
      (frame.channels() != 1 && frame.channels() != 3 && frame.channels() != 4))
    throw PluginRunError(name() + ": expected a non-empty 8-bit frame with 1, 3 or 4 channels, got " +
                         cv::typeToString(frame.type()) + " " + std::to_string(frame.cols) + "x" +
                         std::to_string(frame.rows));
  cv::Mat out(frame.size(), CV_8UC1);
  char error[512] = {0};
  check_call(table_->run(frame.data, frame.cols, frame.rows, frame.channels(), frame.step, out.data, out.step, error,
                         sizeof error),
             error, *this, "run");
  return out;
}

cv::Mat Plugin::run_planes(const std::vector<cv::Mat>& planes) const {
  if (planes.size() != static_cast<std::size_t>(plane_count()))
    throw PluginRunError(name() + ": expected " + std::to_string(plane_count()) + " planes, got " +
                         std::to_string(planes.size()));
  // One stride for all planes, as the ABI has it: continuous copies of any plane that differs.
  cv::Size size;
  for (const cv::Mat& p : planes)
    if (!p.empty()) size = p.size();
  if (size.area() == 0) throw PluginRunError(name() + ": every plane is empty");
  std::vector<cv::Mat> held;
  std::vector<const float*> pointers;
  for (const cv::Mat& p : planes) {
    if (p.empty()) {
      pointers.push_back(nullptr);
      continue;
    }
    if (p.type() != CV_32FC1 || p.size() != size)
      throw PluginRunError(name() + ": every plane must be CV_32FC1 of one size, got " + cv::typeToString(p.type()) +
                           " " + std::to_string(p.cols) + "x" + std::to_string(p.rows));
    held.push_back(p.isContinuous() ? p : p.clone());
    pointers.push_back(held.back().ptr<float>());
  }
  cv::Mat out(size, CV_8UC1);
  char error[512] = {0};
  check_call(table_->run_planes(pointers.data(), plane_count(), size.width, size.height, size.width * sizeof(float),
                                out.data, out.step, error, sizeof error),
             error, *this, "run_planes");
  return out;
}

}  // namespace cgpip::deploy
