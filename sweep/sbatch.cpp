#include "sweep/sbatch.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "params/input_error.hpp"

namespace vibrocoat::sweep {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool sbatch_safe_path(const std::filesystem::path& path) {
  const std::string s = path.string();
  return !s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                           "0123456789._/+-=,@:~") == std::string::npos;
}

std::string sbatch_script(const SbatchOptions& o) {
  if (!sbatch_safe_path(o.out))
    throw params::InputError(fmt::format(
        "--out {}: an sbatch script names the sweep directory in #SBATCH lines, which are not "
        "shell and cannot quote: use a path of letters, digits and ._/+-=,@:~ only", o.out.string()));
  const std::size_t tasks = std::max<std::size_t>(1, o.tasks);
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", o.job_name);
  s += fmt::format("#SBATCH --array=0-{}\n", tasks - 1);
  s += "#SBATCH --ntasks=1\n";
  s += fmt::format("#SBATCH --cpus-per-task={}\n", std::max<std::size_t>(1, o.cpus_per_task));
  s += fmt::format("#SBATCH --chdir={}\n", o.out.string());
  s += "#SBATCH --output=slurm/%A_%a.out\n";
  if (!o.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  s += fmt::format(
      "# Written by `vibrocoat sweep --print-sbatch`; submit with `sbatch THIS_SCRIPT`.\n"
      "# Array task i runs shard i/{} (grid points k with k mod {} = i; vibrocoat reads\n"
      "# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT). Finished points are\n"
      "# skipped, so submitting again resumes. When every task has ended:\n"
      "#   vibrocoat sweep --merge {}\n",
      tasks, tasks, o.out.string());
  s += "set -euo pipefail\n";
  s += "exec";
  for (const auto& a : o.command) {
    s += ' ';
    s += shell_quote(a);
  }
  s += "\n";
  return s;
}

}  // namespace vibrocoat::sweep
