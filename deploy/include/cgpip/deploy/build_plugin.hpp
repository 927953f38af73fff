#pragma once
// Compiling an exported filter into a plugin (plugin_abi.h) with the system compiler.
//
// The export is the folder `cgpip export` writes, or OUT/export of `cgpip train`. Its export.json
// (codegen/export_manifest.hpp) names the files: the class's header and source (the plain target), their runtime,
// and the detector file they were generated from, which verify_plugin.hpp checks the plugin against; deploy
// knows no file name of the export beyond export.json. build_plugin() writes, into a build folder (default
// <export>/plugin):
//   cgpip_plugin_abi.h   plugin_abi.h, byte for byte, so the plugin and the host share one declaration;
//   cgpip_plugin.cpp     the wrapper: the C ABI around <Name>Filter, catching every exception;
//   lib<Name>Filter.so   the plugin, and lib<Name>Filter.so.stamp, a hash of everything that went into it.
// and runs, without a shell,
//   $CXX -std=c++17 -O2 -fPIC -shared -fvisibility=hidden -I<export> -I<build> $(pkg-config --cflags opencv4)
//        cgpip_plugin.cpp <Name>Filter.cpp -o lib<Name>Filter.so -Wl,--as-needed $(pkg-config --libs opencv4)
//        -Wl,--no-undefined
// ($CXX may hold several words, e.g. "ccache g++"; default c++ from PATH). A plugin whose stamp matches its
// inputs is reused, as make would, unless `force`.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cgpip/codegen/export_manifest.hpp"
#include "cgpip/deploy/errors.hpp"

namespace cgpip::deploy {

struct ExportedFilter {
  std::filesystem::path dir;                              // the folder holding the files below
  std::string class_name;                                 // e.g. "BlueCupFilter"
  std::filesystem::path header, source, runtime, genome;  // by their roles in export.json; genome: "detector"
  codegen::ExportManifest manifest;
};

// Reads the export.json of dir, or of dir/export (a `cgpip train` folder). Throws ExportError naming the folder
// and what is wrong: no such folder, no export.json (an export of an earlier cgpip, which had none, is refused
// with the command that re-exports it), a malformed one, a file it names missing or outside the folder, an
// icVision export (which needs icVision to build); PluginAbiError for an export of another plugin ABI version.
ExportedFilter find_export(const std::filesystem::path& dir);

struct BuildOptions {
  std::filesystem::path out_dir;  // empty: <export>/plugin
  bool force = false;             // compile even when an up-to-date plugin is there
};

struct BuildResult {
  std::filesystem::path library, wrapper;
  std::vector<std::string> command;  // argv of the compiler
  std::string command_line;          // the same, quoted for a shell
  std::string output;                // what the compiler printed
  double seconds = 0;                // compile time; 0 when reused
  bool compiled = false;             // false: an up-to-date plugin was reused
};

// A compile that failed, or could not be set up; the message holds the command and the compiler's output.
class BuildError : public DeployError {
 public:
  explicit BuildError(const std::string& message, BuildResult result = {})
      : DeployError(message), result_(std::move(result)) {}
  const BuildResult& result() const { return result_; }

 private:
  BuildResult result_;
};

// Throws BuildError when the compiler cannot be run or fails, pkg-config cannot give OpenCV's flags, or the build
// folder cannot be written.
BuildResult build_plugin(const ExportedFilter& filter, const BuildOptions& options = {});

// The wrapper's text for a class (what build_plugin writes as cgpip_plugin.cpp).
std::string plugin_wrapper_source(const std::string& class_name);

// The text of plugin_abi.h, embedded at build time.
std::string_view plugin_abi_header_text();

}  // namespace cgpip::deploy
