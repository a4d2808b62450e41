/// The Slurm job script of a sweep: a job array of N tasks (--array=0-(N-1)), task i running
/// shard i/N of the grid (sweep/grid.hpp) with the same vibrocoat command line, so a cluster runs
/// the sweep the way `--shard i/N` runs it by hand. The script is shell (sbatch runs it with bash);
/// every argument in it is single-quoted, so no user text is ever interpreted by the shell.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace vibrocoat::sweep {

struct SbatchOptions {
  std::vector<std::string> command;  // the task's argument vector (vibrocoat's path first)
  std::filesystem::path out;         // the sweep directory, absolute (task logs: out/slurm/)
  std::size_t tasks = 1;             // array size N
  std::size_t cpus_per_task = 1;     // points run at once in each task
  std::string job_name = "vibrocoat-sweep";
  std::string time_limit;            // sbatch --time (empty: the partition's default)
  std::string partition;             // sbatch --partition (empty: the default partition)
};

/// The script text. Throws params::InputError when `out` holds characters that #SBATCH lines
/// cannot carry (they are read by sbatch, not by a shell, and have no quoting).
std::string sbatch_script(const SbatchOptions& options);

/// `s` single-quoted for a POSIX shell ('\'' for each quote inside).
std::string shell_quote(const std::string& s);

}  // namespace vibrocoat::sweep
