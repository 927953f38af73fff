#pragma once
// The whole of `cgpip deploy` as one call, for the command and for the bridge (which deploys the filters it is
// given): find the export, build the plugin (or reuse an up-to-date one), load it, verify it against the
// interpreter, and hand it out only when it passed.

#include <filesystem>
#include <vector>

#include "cgpip/deploy/build_plugin.hpp"
#include "cgpip/deploy/plugin.hpp"
#include "cgpip/deploy/verify_plugin.hpp"

namespace cgpip::deploy {

struct DeployOptions {
  BuildOptions build;
  std::vector<SampleFrame> samples;  // empty: demo_sample_frames(2)
};

struct DeployedFilter {
  ExportedFilter filter;
  BuildResult build;
  Plugin plugin;
  Verification verification;  // passed
};

// Throws ExportError or PluginAbiError (find_export, the reference), BuildError, PluginLoadError, PluginAbiError, or
// VerificationError. A refused plugin's library
// and stamp are removed, so that nothing loads it by mistake and the next deploy compiles afresh.
DeployedFilter deploy_filter(const std::filesystem::path& dir, const DeployOptions& options = {});

}  // namespace cgpip::deploy
