#include "cgpip/deploy/deploy_filter.hpp"

namespace cgpip::deploy {

namespace fs = std::filesystem;

DeployedFilter deploy_filter(const fs::path& dir, const DeployOptions& options) {
  ExportedFilter filter = find_export(dir);
  // The reference first: an export whose genome cannot be read is refused before seconds of compiling.
  const Reference reference = load_reference(filter.genome);
  BuildResult build = build_plugin(filter, options.build);
  auto discard = [&] {
    std::error_code ec;
    fs::remove(build.library.string() + ".stamp", ec);
    fs::remove(build.library, ec);
  };
  Plugin plugin = [&] {
    try {
      return Plugin::load(build.library);
    } catch (const PluginLoadError&) {
      discard();
      throw;
    } catch (const PluginAbiError&) {
      discard();
      throw;
    }
  }();
  Verification v = verify_plugin(plugin, reference, options.samples.empty() ? demo_sample_frames(2) : options.samples);
  if (!v.passed()) {
    discard();
    throw VerificationError(v.message() + "\n(" + build.library.string() + " removed)");
  }
  return DeployedFilter{std::move(filter), std::move(build), std::move(plugin), std::move(v)};
}

}  // namespace cgpip::deploy
