/// Output files of the vibrocoat CLI: atomic writes and the JSON conventions (runs/), and the
/// figures drawn by the Python scripts.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::app {

// The result-file conventions live in runs/ (shared with the Python package).
using runs::json_escape;
using runs::json_number;
using runs::JsonObject;
using runs::read_file_text;
using runs::write_file_atomic;

/// Runs `python3 scripts/<script> args...` to draw a figure: spawned with an argument vector
/// (posix_spawnp, never a shell), stdout to /dev/null. Returns false (and prints a warning) when
/// the plot could not be made; the data files are written either way.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace vibrocoat::app
