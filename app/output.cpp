#include "app/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <iostream>

namespace vibrocoat::app {

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("VIBROCOAT_SCRIPTS");
  const std::string dir = env ? env : VIBROCOAT_SCRIPTS_DIR;
  // Debian's interpreter, where python3-matplotlib lives (a PATH python3 may be another one).
  const char* py_env = std::getenv("VIBROCOAT_PYTHON");
  const std::string python = py_env                                             ? py_env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                            : "python3";
  // The scripts take positional paths: "./" keeps a relative path with a leading dash a path.
  std::vector<std::string> argv_text{python, dir + "/" + script};
  for (const auto& a : args) argv_text.push_back(!a.empty() && a[0] == '-' ? "./" + a : a);
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawn = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  bool ok = spawn == 0;
  if (ok) {
    while (::waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) {
        ok = false;
        break;
      }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (!ok) {
    std::cerr << "vibrocoat: warning: plot " << script << " failed (is python3-matplotlib "
                 "installed? run scripts/setup.sh)\n";
    return false;
  }
  return true;
}

}  // namespace vibrocoat::app
