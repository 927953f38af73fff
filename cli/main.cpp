// cgpip: evolve image filters that segment one object (CGP-IP), apply them, and make demo data.

#include <iostream>

#include "cgpip/island/image_memory.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  cgpip::keep_freed_image_memory();
  CLI::App app{
      "cgpip: Cartesian Genetic Programming for Image Processing.\n"
      "Evolves a graph of OpenCV operations that segments one object from a few images with rough masks."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cgpip 0.1.0");
  cgpip::add_train_command(app);
  cgpip::add_server_command(app);
  cgpip::add_island_command(app);
  cgpip::add_submit_command(app);
  cgpip::add_job_state_commands(app);
  cgpip::add_results_command(app);
  cgpip::add_apply_command(app);
  cgpip::add_export_command(app);
  cgpip::add_deploy_command(app);
  cgpip::add_localise_command(app);
  cgpip::add_sim_command(app);
  cgpip::add_bridge_command(app);
  cgpip::add_demo_scenes_command(app);
  cgpip::add_help_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cgpip::ExitStatus& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "cgpip: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
