#pragma once
// Each subcommand of `cgpip` registers itself on the app; its callback does the work and throws
// cgpip::UsageError or another exception with a message for the user on failure.

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace cgpip {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A flag that turns `on` off. CLI11's own form of it, "!--no-x", shows in the help as "--no-x{false}". `on` must
// outlive the parse.
inline CLI::Option* add_off_flag(CLI::App& cmd, const std::string& name, bool& on, const std::string& description) {
  return cmd.add_flag_callback(
      name, [&on] { on = false; }, description);
}

// Ends the command with this exit code, quietly (e.g. `cgpip wait` for a cancelled job).
struct ExitStatus {
  int code;
};

void add_train_command(CLI::App& app);
void add_server_command(CLI::App& app);
void add_island_command(CLI::App& app);
void add_submit_command(CLI::App& app);
void add_job_state_commands(CLI::App& app);  // status, wait, cancel
void add_results_command(CLI::App& app);
void add_deploy_command(CLI::App& app);
void add_localise_command(CLI::App& app);  // localise train|predict
void add_sim_command(CLI::App& app);
void add_bridge_command(CLI::App& app);
void add_apply_command(CLI::App& app);
void add_demo_scenes_command(CLI::App& app);
void add_export_command(CLI::App& app);
// `help` and `completion`: they read the commands registered before them.
void add_help_commands(CLI::App& app);

}  // namespace cgpip
