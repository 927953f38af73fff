#include <iostream>

#include "cgpip/datasets/demo_scenes.hpp"
#include "commands.hpp"

namespace cgpip {

void add_demo_scenes_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo-scenes", "Generate the demo dataset: toy blocks and cups on a table; the target is the blue cup");
  auto options = std::make_shared<DemoSceneOptions>();
  auto out = std::make_shared<std::string>("demo-scenes");
  cmd->add_option("--out", *out, "Folder to write images/, masks/ and validation/ into")->capture_default_str();
  cmd->add_option("--train", options->train, "Training scenes")->capture_default_str();
  cmd->add_option("--validation", options->validation, "Validation scenes")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Scene generator seed")->capture_default_str();
  cmd->callback([options, out] {
    const std::size_t n = write_demo_scenes(*out, *options);
    std::cout << "wrote " << n << " scenes to " << *out << "\n";
  });
}

}  // namespace cgpip
