// `cgpip deploy FILTER_DIR`: compile an exported filter into a plugin, verify it against the interpreter, and say
// where it is and how fast it runs.

#include <cstdio>
#include <iostream>

#include "cgpip/deploy/deploy_filter.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

namespace fs = std::filesystem;

struct DeployArgs {
  std::string dir;
  std::string out;
  std::vector<std::string> samples;
  int scenes = 2;
  bool rebuild = false;
  double timing = 0.3;
};

std::string ms(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.3f ms" : "%.1f ms", v);
  return buf;
}

void run(const DeployArgs& args) {
  if (args.scenes < 1 && args.samples.empty())
    throw UsageError("--scenes must be at least 1 when no --sample is given");
  if (args.timing < 0) throw UsageError("--timing must not be negative");
  deploy::DeployOptions options;
  options.build.out_dir = args.out;
  options.build.force = args.rebuild;
  try {
    for (const std::string& s : args.samples) options.samples.push_back(deploy::load_sample_frame(s));
  } catch (const deploy::SampleFrameError& e) {
    throw UsageError(e.what());
  }
  if (options.samples.empty()) options.samples = deploy::demo_sample_frames(static_cast<std::size_t>(args.scenes));

  deploy::DeployedFilter d = [&] {
    try {
      return deploy::deploy_filter(args.dir, options);
    } catch (const deploy::ExportError& e) {
      // A folder that is not an export is the user's to fix; a compile, a plugin that fails to load or verify is not.
      throw UsageError(e.what());
    }
  }();

  std::cout << "filter: " << d.filter.class_name << " from " << d.filter.dir.string() << "\n";
  if (d.build.compiled) {
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.1f s", d.build.seconds);
    std::cout << "compiled in " << secs << ": " << d.build.command_line << "\n";
  } else {
    std::cout << "up to date: the plugin was compiled from these very files before (--rebuild compiles again)\n";
  }
  std::cout << "verified: " << d.verification.message() << "\n";
  if (args.timing > 0) {
    const cv::Mat& frame = options.samples.front().frame;
    const deploy::FrameTimes t =
        deploy::time_per_frame(d.plugin, deploy::load_reference(d.filter.genome), frame, args.timing);
    std::cout << "time per frame (" << frame.cols << "x" << frame.rows << ", median): plugin " << ms(t.plugin_ms)
              << " over " << t.plugin_runs << " runs, interpreter " << ms(t.interpreter_ms) << " over "
              << t.interpreter_runs << " runs\n";
  }
  std::cout << "plugin: " << d.build.library.string() << "\n";
}

}  // namespace

void add_deploy_command(CLI::App& app) {
  auto args = std::make_shared<DeployArgs>();
  auto* cmd = app.add_subcommand(
      "deploy", "Compile an exported filter into a plugin (shared library) and verify it against the interpreter");
  cmd->add_option("FILTER_DIR", args->dir,
                  "Folder written by `cgpip export` (or a `cgpip train` folder, whose export/ is used)")
      ->required();
  cmd->add_option("--out", args->out, "Build folder for the wrapper and the plugin (default: FILTER_DIR/plugin)");
  cmd->add_option("--sample", args->samples, "Image to verify on (repeatable; default: demo scenes)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenes", args->scenes, "Demo scenes to verify on when no --sample is given")
      ->capture_default_str();
  cmd->add_flag("--rebuild", args->rebuild, "Compile even when an up-to-date plugin is there");
  cmd->add_option("--timing", args->timing, "Seconds to time each of plugin and interpreter; 0: no timing")
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
