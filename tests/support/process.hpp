/// Runs a program from a test with an argument vector (fork + execv, never a shell), in a given
/// working directory, with stdout and stderr captured, a timeout, and the child's pid available
/// for signals while it runs. The vibrocoat executable comes from VIBROCOAT_BIN (set by ctest);
/// a missing binary fails the test instead of skipping it.
#pragma once
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vibrocoat::testing {

struct ProcessResult {
  int status = -1;         // exit status when the child exited
  int signal = 0;          // the signal that ended it, else 0
  bool timed_out = false;  // killed by the timeout
  long max_rss_kb = 0;     // the child's peak resident set (wait4's ru_maxrss, kB)
  std::string out, err;
};

/// The vibrocoat executable under test; REQUIREs that it exists.
inline std::string vibrocoat_bin() {
  const char* bin = std::getenv("VIBROCOAT_BIN");
  REQUIRE_MESSAGE(bin != nullptr, "VIBROCOAT_BIN is not set (run the test through ctest)");
  REQUIRE_MESSAGE(std::filesystem::exists(bin), "VIBROCOAT_BIN " << bin << " does not exist");
  return bin;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Process {
 public:
  /// Starts argv[0] (a path) with argv in `cwd` (empty: the current directory).
  explicit Process(const std::vector<std::string>& argv, const std::filesystem::path& cwd = {}) {
    static int serial = 0;
    const auto base = std::filesystem::temp_directory_path() /
                      ("vibrocoat_proc_" + std::to_string(::getpid()) + "_" + std::to_string(serial++));
    out_path_ = base.string() + ".out";
    err_path_ = base.string() + ".err";
    program_ = std::filesystem::canonical(argv.at(0));
    std::vector<std::string> args = argv;
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
      const int o = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int e = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
      ::execv(cargs[0], cargs.data());
      ::_exit(127);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::filesystem::remove(out_path_);
    std::filesystem::remove(err_path_);
  }
  pid_t pid() const { return pid_; }
  void send(int sig) const { ::kill(pid_, sig); }
  /// Waits until the child runs the started program (not the forked test before its exec, which
  /// has the test framework's handlers) and that program has a handler for `sig` (its SigCgt
  /// mask in /proc/PID/status); false if it ended or `timeout_s` passed. A signal sent before the
  /// handler exists takes its default action, which is not what a test of the handler wants.
  bool wait_until_catching(int sig, double timeout_s = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    const std::string proc = "/proc/" + std::to_string(pid_);
    while (!finished() && std::chrono::steady_clock::now() < end) {
      std::error_code ec;
      if (std::filesystem::read_symlink(proc + "/exe", ec) != program_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      std::ifstream in(proc + "/status");
      std::string line;
      while (std::getline(in, line))
        if (line.rfind("SigCgt:", 0) == 0 &&
            (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1) & 1ULL) != 0)
          return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  /// Waits until the child's stderr so far contains `text` (true), or it ended or `timeout_s`
  /// passed (false): for a message a long run prints before its work, whatever the machine's load.
  bool wait_for_stderr(const std::string& text, double timeout_s = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (slurp(err_path_).find(text) != std::string::npos) return true;
      if (finished()) return slurp(err_path_).find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  /// True once the child has ended (reaps it).
  bool finished() {
    if (reaped_) return true;
    int st = 0;
    struct rusage ru {};
    if (::wait4(pid_, &st, WNOHANG, &ru) == pid_) {
      reaped_ = true;
      status_ = st;
      max_rss_kb_ = ru.ru_maxrss;
    }
    return reaped_;
  }
  /// Waits at most `timeout_s`, then kills; returns the outcome and the captured streams.
  ProcessResult wait(double timeout_s = 120) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    ProcessResult r;
    while (!finished()) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        r.timed_out = true;
        struct rusage ru {};
        ::wait4(pid_, &status_, 0, &ru);
        max_rss_kb_ = ru.ru_maxrss;
        reaped_ = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (WIFEXITED(status_)) r.status = WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) r.signal = WTERMSIG(status_);
    r.max_rss_kb = max_rss_kb_;
    r.out = slurp(out_path_);
    r.err = slurp(err_path_);
    return r;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  long max_rss_kb_ = 0;
  std::string out_path_, err_path_;
  std::filesystem::path program_;  // argv[0], canonical (what /proc/PID/exe shows after exec)
};

/// Runs `vibrocoat args...` to completion.
inline ProcessResult run_vibrocoat(std::vector<std::string> args,
                                   const std::filesystem::path& cwd = {}, double timeout_s = 120) {
  args.insert(args.begin(), vibrocoat_bin());
  Process p(args, cwd);
  return p.wait(timeout_s);
}

}  // namespace vibrocoat::testing
