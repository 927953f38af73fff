#pragma once
// Each subcommand of `cgpip` registers itself on the app; its callback does the work and throws
// cgpip::UsageError or another exception with a message for the user on failure.

#include <stdexcept>

#include <CLI/CLI.hpp>

namespace cgpip {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void add_train_command(CLI::App& app);
void add_apply_command(CLI::App& app);
void add_demo_scenes_command(CLI::App& app);
void add_export_command(CLI::App& app);

}  // namespace cgpip
