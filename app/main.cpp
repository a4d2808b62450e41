// vibrocoat: the command-line front end. Exit status: 0 success, 2 bad input, 1 numerical or
// internal failure (INTERFACE.md).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "app/commands.hpp"
#include "app/input_error.hpp"

int main(int argc, char** argv) {
  using namespace vibrocoat::app;
  CLI::App root{"vibrocoat: tablet motion in a vibratory (rocking-drum) coating pan"};
  root.set_version_flag("--version", std::string("vibrocoat ") + VIBROCOAT_VERSION);
  root.require_subcommand(1);
  add_run_command(root);
  add_trajectory_command(root);
  add_sweep_command(root);
  add_bifurcation_command(root);
  add_bench_command(root);
  add_dem_command(root);
  add_crosscheck_command(root);
  add_contact_command(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return 2;
  } catch (const InputError& e) {
    std::cerr << "vibrocoat: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vibrocoat: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
