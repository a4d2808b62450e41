// vibrocoat: the command-line front end. Exit status: 0 success, 2 bad input, 1 numerical or
// internal failure (INTERFACE.md), 128 + signal when SIGINT/SIGTERM stopped a long command.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"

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
  add_analyze_command(root);
  add_keys_command(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return root.exit(e);
  } catch (const CLI::RuntimeError& e) {  // a command's own non-zero status (a ParseError in CLI11)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::cerr << "vibrocoat: error: ";  // CLI11's message names the flag or subcommand
    root.exit(e);
    return 2;
  } catch (const Interrupted& e) {
    std::cerr << "\nvibrocoat: " << e.what() << "\n";
    return e.exit_status();
  } catch (const InputError& e) {
    std::cerr << "vibrocoat: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vibrocoat: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
