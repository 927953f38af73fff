#include "cgpip/deploy/build_plugin.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "cgpip/deploy/plugin_abi.h"
#include "command_line.hpp"

namespace cgpip::deploy {

namespace detail {
extern const char kPluginAbiText[];
}

namespace fs = std::filesystem;

static_assert(codegen::kPluginAbiVersion == CGPIP_PLUGIN_ABI_VERSION,
              "codegen shapes the plain target for another plugin ABI than plugin_abi.h defines");

namespace {

constexpr const char* kAbiHeaderName = "cgpip_plugin_abi.h";
constexpr const char* kWrapperName = "cgpip_plugin.cpp";
std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw BuildError("cannot read " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw BuildError("cannot write " + file.string());
}

// Writes only when the text changed, so that an up-to-date build folder is left untouched.
void update_text(const fs::path& file, const std::string& text) {
  std::error_code ec;
  if (fs::is_regular_file(file, ec) && read_text(file) == text) return;
  write_text(file, text);
}

// FNV-1a, 64 bit: a stable hash (unlike std::hash) of what went into a plugin, for the stamp file.
std::uint64_t fnv1a(std::uint64_t h, std::string_view bytes) {
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::vector<std::string> opencv_flags() {
  const detail::ProcessResult r = detail::run_process({"pkg-config", "--cflags", "--libs", "opencv4"});
  if (!r.started) throw BuildError("cannot run pkg-config, which gives OpenCV's compile flags: " + r.output);
  if (r.exit_code != 0) throw BuildError("pkg-config --cflags --libs opencv4 failed:\n" + r.output);
  return detail::split_words(r.output);
}

std::vector<std::string> compiler_words() {
  const char* cxx = std::getenv("CXX");
  std::vector<std::string> words = detail::split_words(cxx ? cxx : "");
  if (words.empty()) words = {"c++"};
  return words;
}

}  // namespace

std::string_view plugin_abi_header_text() { return detail::kPluginAbiText; }

namespace {

// A folder without export.json: an export of a cgpip that wrote none (its layout was only guessed from file
// names), or not an export at all.
[[noreturn]] void no_manifest(const fs::path& where) {
  std::error_code ec;
  bool code = false;
  for (const fs::directory_entry& e : fs::directory_iterator(where, ec)) {
    const std::string f = e.path().filename().string();
    code = code || (f.size() > 8 && (f.ends_with("Filter.hpp") || f.ends_with("Filter.h")));
  }
  if (code)
    throw ExportError(where.string() + ": no " + std::string(codegen::kExportManifestName) +
                      ": this export was written by an earlier cgpip, which did not record its files; export it again "
                      "(cgpip export BEST_JSON --out " +
                      where.string() + ") to deploy it");
  throw ExportError(where.string() + ": no exported filter here (no " + std::string(codegen::kExportManifestName) +
                    ", which `cgpip export` writes, and no `cgpip train` folder with export/ inside)");
}

fs::path required_file(const fs::path& where, const std::string& relative, const char* role,
                       const std::string& class_name) {
  fs::path file;
  try {
    file = codegen::export_file(where, relative);
  } catch (const codegen::ExportManifestError& e) {
    throw ExportError(std::string(e.what()) + " (files." + role + " of " + std::string(codegen::kExportManifestName) +
                      ")");
  }
  if (!fs::is_regular_file(file))
    throw ExportError(where.string() + ": no " + relative + " (files." + role + " of " +
                      std::string(codegen::kExportManifestName) + ", written with " + class_name + ")");
  return file;
}

}  // namespace

ExportedFilter find_export(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw ExportError(dir.string() + ": no such folder");
  if (!fs::is_directory(dir, ec))
    throw ExportError(dir.string() + ": not a folder (give the folder `cgpip export` wrote)");
  fs::path where = dir;
  // `cgpip train --out OUT` writes its export into OUT/export: take the run's folder too.
  if (!fs::exists(dir / codegen::kExportManifestName, ec) && fs::is_directory(dir / "export", ec))
    where = dir / "export";
  if (!fs::exists(where / codegen::kExportManifestName, ec)) no_manifest(where);
  ExportedFilter f;
  f.dir = where;
  try {
    f.manifest = codegen::load_manifest(where);
  } catch (const codegen::ExportManifestError& e) {
    throw ExportError(e.what());
  }
  const codegen::ExportManifest& m = f.manifest;
  f.class_name = m.class_name;
  if (m.target == codegen::ExportTarget::icvision)
    throw ExportError(where.string() + ": " + m.class_name +
                      " is an icVision export, which builds only inside icVision; export the plain target "
                      "(cgpip export --target plain) to deploy it");
  if (m.plugin_abi_version != CGPIP_PLUGIN_ABI_VERSION)
    throw PluginAbiError(where.string() + ": exported for plugin ABI version " +
                         std::to_string(m.plugin_abi_version.value_or(0)) + ", this cgpip builds version " +
                         std::to_string(CGPIP_PLUGIN_ABI_VERSION) + ": export it again with this cgpip");
  // The wrapper includes "<class>.hpp" from the export folder.
  if (m.files.header != m.class_name + ".hpp")
    throw ExportError(where.string() + ": " + std::string(codegen::kExportManifestName) + ": files.header is not " +
                      m.class_name + ".hpp, the header the plugin's wrapper includes");
  f.header = required_file(where, m.files.header, "header", m.class_name);
  f.source = required_file(where, m.files.source, "source", m.class_name);
  f.runtime = required_file(where, m.files.runtime, "runtime", m.class_name);
  f.genome = required_file(where, m.files.detector, "detector", m.class_name);
  return f;
}

std::string plugin_wrapper_source(const std::string& class_name) {
  std::string text =
      R"(// Generated by `cgpip deploy`: the C ABI of cgpip_plugin_abi.h around @C@, from @C@.hpp next to the
// exported filter. Regenerated on every deploy; do not edit.
#include <cstddef>
#include <cstring>
#include <exception>
#include <type_traits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "cgpip_plugin_abi.h"
#include "@C@.hpp"

namespace {

using Filter = @C@;

// What the filter was compiled with, read from the class itself rather than from any record of the export, so that
// the host sees what this library really runs. Detection idioms, because a Type A filter has no kInverse, a vote has
// kQuorum and no constants of one endpoint, each
// endpoint declares only the constants it reads (kThreshold; none for Otsu; kBlockRadius and kOffset), and a
// filter of other than 7 planes has no apply(frame) and no kUsedPlanes.
template <class F, class = void>
struct Vote : std::false_type {};
template <class F>
struct Vote<F, std::void_t<decltype(F::kQuorum)>> : std::true_type {};
template <class F, class = void>
struct Mask {
  static constexpr int binary = Vote<F>::value ? 1 : 0, inverted = 0;
};
template <class F>
struct Mask<F, std::void_t<decltype(F::kInverse)>> {
  static constexpr int binary = 1, inverted = F::kInverse ? 1 : 0;
};
template <class F, class = void>
struct Threshold {
  static constexpr bool present = false;
  static constexpr double value = 0.0;
};
template <class F>
struct Threshold<F, std::void_t<decltype(F::kThreshold)>> {
  static constexpr bool present = true;
  static constexpr double value = F::kThreshold;
};
template <class F, class = void>
struct Adaptive {
  static constexpr bool present = false;
  static constexpr int block_radius = 0, offset = 0;
};
template <class F>
struct Adaptive<F, std::void_t<decltype(F::kBlockRadius), decltype(F::kOffset)>> {
  static constexpr bool present = true;
  static constexpr int block_radius = F::kBlockRadius, offset = F::kOffset;
};
// A mask of neither a threshold nor a local mean is Otsu's, the one endpoint without constants; a vote (kQuorum)
// has its members' endpoints.
template <class F>
constexpr int endpoint() {
  if (Vote<F>::value) return CGPIP_PLUGIN_ENDPOINT_VOTE;
  if (!Mask<F>::binary || Threshold<F>::present) return CGPIP_PLUGIN_ENDPOINT_THRESHOLD;
  return Adaptive<F>::present ? CGPIP_PLUGIN_ENDPOINT_ADAPTIVE : CGPIP_PLUGIN_ENDPOINT_OTSU;
}
template <class F, class = void>
struct UsedPlanes {
  static constexpr unsigned value = F::kPlaneCount >= 32 ? ~0u : (1u << F::kPlaneCount) - 1u;
};
template <class F>
struct UsedPlanes<F, std::void_t<decltype(F::kUsedPlanes)>> {
  static constexpr unsigned value = F::kUsedPlanes;
};
template <class F, class = void>
struct TakesFrames : std::false_type {};
template <class F>
struct TakesFrames<F, std::void_t<decltype(F::apply(std::declval<const cv::Mat&>()))>> : std::true_type {};

template <class F>
cv::Mat apply_frame(const cv::Mat& frame) {
  if constexpr (TakesFrames<F>::value)
    return F::apply(frame);
  else
    return cv::Mat();
}

int fail(int status, char* error, std::size_t size, const char* text) {
  if (error && size > 0) {
    std::strncpy(error, text, size - 1);
    error[size - 1] = '\0';
  }
  return status;
}

int copy_result(const cv::Mat& result, int width, int height, unsigned char* out, std::size_t out_stride, char* error,
                std::size_t error_size) {
  if (result.type() != CV_8UC1 || result.cols != width || result.rows != height)
    return fail(CGPIP_PLUGIN_FAILED, error, error_size, "the filter returned an image of another size or type");
  result.copyTo(cv::Mat(height, width, CV_8UC1, out, out_stride));
  return CGPIP_PLUGIN_OK;
}

int run(const unsigned char* pixels, int width, int height, int channels, std::size_t stride, unsigned char* out,
        std::size_t out_stride, char* error, std::size_t error_size) {
  try {
    if (!TakesFrames<Filter>::value)
      return fail(CGPIP_PLUGIN_BAD_ARGUMENT, error, error_size, "@C@ reads planes, not a colour frame: use run_planes");
    if (!pixels || !out || width <= 0 || height <= 0 || (channels != 1 && channels != 3 && channels != 4) ||
        stride < static_cast<std::size_t>(width) * static_cast<std::size_t>(channels) ||
        out_stride < static_cast<std::size_t>(width))
      return fail(CGPIP_PLUGIN_BAD_ARGUMENT, error, error_size, "null pointer, empty frame, bad channel count or stride");
    const cv::Mat frame(height, width, CV_8UC(channels), const_cast<unsigned char*>(pixels), stride);
    return copy_result(apply_frame<Filter>(frame), width, height, out, out_stride, error, error_size);
  } catch (const std::exception& e) {
    return fail(CGPIP_PLUGIN_FAILED, error, error_size, e.what());
  } catch (...) {
    return fail(CGPIP_PLUGIN_FAILED, error, error_size, "unknown exception");
  }
}

int run_planes(const float* const* planes, int count, int width, int height, std::size_t stride, unsigned char* out,
               std::size_t out_stride, char* error, std::size_t error_size) {
  try {
    if (!planes || !out || count != Filter::kPlaneCount || width <= 0 || height <= 0 ||
        stride < static_cast<std::size_t>(width) * sizeof(float) || out_stride < static_cast<std::size_t>(width))
      return fail(CGPIP_PLUGIN_BAD_ARGUMENT, error, error_size, "null pointer, wrong plane count, empty planes or bad stride");
    std::vector<cv::Mat> p(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k)
      if (planes[k]) p[static_cast<std::size_t>(k)] = cv::Mat(height, width, CV_32FC1, const_cast<float*>(planes[k]), stride);
    return copy_result(Filter::applyPlanes(p), width, height, out, out_stride, error, error_size);
  } catch (const std::exception& e) {
    return fail(CGPIP_PLUGIN_FAILED, error, error_size, e.what());
  } catch (...) {
    return fail(CGPIP_PLUGIN_FAILED, error, error_size, "unknown exception");
  }
}

const cgpip_plugin_v2 kPlugin = {
    CGPIP_PLUGIN_ABI_VERSION,
    sizeof(cgpip_plugin_v2),
    "@C@",
    "cgpip deploy",
    Filter::kPlaneCount,
    UsedPlanes<Filter>::value,
    Mask<Filter>::binary,
    Mask<Filter>::inverted,
    Threshold<Filter>::value,
    &run,
    &run_planes,
    endpoint<Filter>(),
    Adaptive<Filter>::block_radius,
    Adaptive<Filter>::offset,
};

}  // namespace

// The plugin's only exported symbol (it is compiled with -fvisibility=hidden).
extern "C" __attribute__((visibility("default"))) const cgpip_plugin_v2* cgpip_plugin(void) { return &kPlugin; }
)";
  std::string out;
  for (std::size_t i = 0;;) {
    const std::size_t at = text.find("@C@", i);
    out.append(text, i, at == std::string::npos ? std::string::npos : at - i);
    if (at == std::string::npos) break;
    out += class_name;
    i = at + 3;
  }
  return out;
}

BuildResult build_plugin(const ExportedFilter& filter, const BuildOptions& options) {
  BuildResult r;
  const fs::path out_dir = fs::absolute(options.out_dir.empty() ? filter.dir / "plugin" : options.out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw BuildError("cannot create the build folder " + out_dir.string() + ": " + ec.message());
  r.wrapper = out_dir / kWrapperName;
  r.library = out_dir / ("lib" + filter.class_name + ".so");
  update_text(out_dir / kAbiHeaderName, std::string(plugin_abi_header_text()));
  const std::string wrapper = plugin_wrapper_source(filter.class_name);
  update_text(r.wrapper, wrapper);

  // Compiled to a temporary name of this process and renamed, so a failed or interrupted compile never leaves a
  // half-written library where a plugin is expected, and two deploys of one folder do not write one file.
  const fs::path partial = r.library.string() + ".partial." + std::to_string(::getpid());
  r.command = compiler_words();
  for (const std::string a : {"-std=c++17", "-O2", "-fPIC", "-shared", "-fvisibility=hidden"}) r.command.push_back(a);
  r.command.push_back("-I" + fs::absolute(filter.dir).string());
  r.command.push_back("-I" + out_dir.string());
  const std::vector<std::string> opencv = opencv_flags();
  // pkg-config prints -I/-D and -l/-L together: the compile flags go before the sources, the libraries after.
  std::vector<std::string> libs;
  for (const std::string& f : opencv)
    (f.rfind("-l", 0) == 0 || f.rfind("-L", 0) == 0 || f.rfind("-Wl", 0) == 0 ? libs : r.command).push_back(f);
  r.command.push_back(r.wrapper.string());
  r.command.push_back(fs::absolute(filter.source).string());
  r.command.push_back("-o");
  r.command.push_back(partial.string());
  // pkg-config names every OpenCV module; --as-needed keeps only those the filter uses (core and imgproc), so
  // that loading a plugin does not pull GUI or video libraries into the bridge.
  r.command.push_back("-Wl,--as-needed");
  r.command.insert(r.command.end(), libs.begin(), libs.end());
  // Unresolved symbols are a compile error here instead of a dlopen failure on the robot.
  r.command.push_back("-Wl,--no-undefined");
  r.command_line = detail::shell_line(r.command);

  // The stamp: the command (naming the library, not this process's temporary file) and every input's bytes. The
  // same stamp means the same plugin.
  std::vector<std::string> stamped = r.command;
  std::replace(stamped.begin(), stamped.end(), partial.string(), r.library.string());
  std::uint64_t h = 0xcbf29ce484222325ull;
  h = fnv1a(h, detail::shell_line(stamped));
  for (const fs::path& f : {filter.header, filter.source, filter.runtime}) h = fnv1a(fnv1a(h, read_text(f)), "\n--\n");
  h = fnv1a(fnv1a(h, wrapper), plugin_abi_header_text());
  const fs::path stamp_file = r.library.string() + ".stamp";
  const std::string stamp = hex(h) + "\n";
  if (!options.force && fs::is_regular_file(r.library, ec) && fs::is_regular_file(stamp_file, ec) &&
      read_text(stamp_file) == stamp)
    return r;

  fs::remove(stamp_file, ec);
  fs::remove(partial, ec);
  const auto t0 = std::chrono::steady_clock::now();
  const detail::ProcessResult p = detail::run_process(r.command);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.output = p.output;
  if (!p.started)
    throw BuildError("cannot run the compiler (" + r.command.front() + "; set CXX to choose another): " + p.output +
                         "\n" + "command: " + r.command_line,
                     r);
  if (p.exit_code != 0 || !fs::is_regular_file(partial, ec)) {
    fs::remove(partial, ec);
    throw BuildError("compiling " + filter.class_name + " into a plugin failed (exit status " +
                         std::to_string(p.exit_code) + ")\ncommand: " + r.command_line + "\n" + p.output,
                     r);
  }
  fs::rename(partial, r.library, ec);
  if (ec) throw BuildError("cannot move " + partial.string() + " to " + r.library.string() + ": " + ec.message());
  write_text(stamp_file, stamp);
  r.compiled = true;
  return r;
}

}  // namespace cgpip::deploy
