/// Ctrl-C and SIGTERM for long commands: while an InterruptScope lives, SIGINT and SIGTERM only
/// set a flag; the command polls `interrupt_requested()` between chunks of work, saves what it
/// can (a checkpoint, finished outputs) and throws Interrupted, which main() turns into exit
/// status 128 + signal with the message (how to resume). A second signal of the same kind while
/// the flag is set is the default action again (kills), so a stuck save can still be stopped.
#pragma once
#include <csignal>
#include <stdexcept>
#include <string>

namespace vibrocoat::app {

/// Thrown by a command that stopped on a signal; what() says what was kept and how to resume.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message)
      : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }
  int exit_status() const { return 128 + signal_; }

 private:
  int signal_;
};

/// Installs the SIGINT/SIGTERM handlers for its lifetime (and restores the previous ones). A scope
/// begun while another lives (a command run by a command, e.g. `sweep`'s points, from any thread)
/// changes nothing: the outer scope's flag stays set, so the outer command stops too.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_{}, old_term_{};
  bool nested_ = false;
};

/// The signal received since the scope began (SIGINT or SIGTERM), or 0.
int interrupt_requested();

/// "SIGINT" / "SIGTERM".
std::string signal_name(int signal);

}  // namespace vibrocoat::app
