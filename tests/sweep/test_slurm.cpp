// A sweep as a real Slurm job array: a one-node cluster on localhost started by the test itself
// (munged with its own key, slurmctld and slurmd in the foreground, a generated slurm.conf with
// every state, spool, pid and log path and free ports under the test's temporary folder), the
// 6-point grid's `--print-sbatch` script submitted with sbatch, waited for (120 s at most), merged
// and compared byte for byte with the same grid run locally; then the daemons stopped by PID.
// Without Debian's slurm-wlm and munge (scripts/setup_slurm.sh) the test reports SKIPPED: this
// executable exits 77, which ctest's SKIP_RETURN_CODE turns into a skip, never a pass.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::Process;
using vibrocoat::testing::ProcessResult;
using vibrocoat::testing::slurp;

bool g_skipped = false;

const std::vector<std::string> kPrograms{"/usr/sbin/munged", "/usr/sbin/slurmctld",
                                         "/usr/sbin/slurmd", "/usr/bin/sbatch", "/usr/bin/squeue",
                                         "/usr/bin/sinfo"};

// A TCP port nobody listens on right now (the kernel's choice for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  socklen_t len = sizeof a;
  REQUIRE(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0);
  ::close(fd);
  return ntohs(a.sin_port);
}

ProcessResult run(const std::vector<std::string>& argv, double timeout_s = 30) {
  Process p(argv);
  return p.wait(timeout_s);
}

// A daemon in the foreground: `$!` is its own PID; stopped by that PID (SIGTERM, then SIGKILL
// after 10 s) when the test ends, whatever happened.
class Daemon {
 public:
  explicit Daemon(std::vector<std::string> argv) : name_(argv.at(0)), p_(std::move(argv)) {}
  ~Daemon() {
    if (p_.finished()) return;
    p_.send(SIGTERM);
    const auto r = p_.wait(10);
    if (r.timed_out) std::cerr << name_ << " ignored SIGTERM for 10 s and was killed\n";
  }
  bool alive() { return !p_.finished(); }
  pid_t pid() const { return p_.pid(); }

 private:
  std::string name_;
  Process p_;
};

bool wait_for(const std::function<bool()>& ready, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

std::vector<std::string> sweep_args(const fs::path& scene, const fs::path& out) {
  return {vibrocoat::testing::vibrocoat_bin(), "sweep", scene.string(), "--grid", "Fr=2:4:1",
          "--grid", "a_over_R=0.02,0.03", "--out", out.string()};
}

}  // namespace

TEST_CASE("a 6-point sweep run as a Slurm job array on a one-node cluster merges to the local run's table byte for byte") {
  for (const auto& p : kPrograms)
    if (!fs::exists(p)) {
      std::cout << "SKIPPED: " << p << " is not installed (scripts/setup_slurm.sh installs "
                                       "Debian's slurm-wlm and munge)\n";
      g_skipped = true;
      return;
    }
  if (::geteuid() != 0) {  // the generated slurm.conf runs the daemons and the jobs as root
    std::cout << "SKIPPED: the one-node cluster runs as root (SlurmUser=root); run as root\n";
    g_skipped = true;
    return;
  }
  const fs::path tmp = fs::temp_directory_path() / ("vibrocoat_slurm_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  struct RemoveAtEnd {  // declared before the daemons: runs after they have stopped
    fs::path dir;
    ~RemoveAtEnd() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } remove_at_end{tmp};
  fs::create_directories(tmp / "munge");
  fs::create_directories(tmp / "state");
  fs::create_directories(tmp / "spool");
  fs::permissions(tmp / "munge", fs::perms::owner_all);  // munged demands 0700 and a 0400 key
  {
    std::random_device rd;
    std::string key(1024, '\0');
    for (auto& c : key) c = static_cast<char>(rd() & 0xff);
    std::ofstream(tmp / "munge/munge.key", std::ios::binary) << key;
  }
  fs::permissions(tmp / "munge/munge.key", fs::perms::owner_read);
  const std::string socket = (tmp / "munge/munge.socket").string();
  Daemon munged({"/usr/sbin/munged", "--force", "-F", "--key-file", (tmp / "munge/munge.key").string(),
                 "--socket", socket, "--pid-file", (tmp / "munge/munged.pid").string(),
                 "--log-file", (tmp / "munge/munged.log").string(), "--seed-file",
                 (tmp / "munge/munged.seed").string()});
  const bool munge_up =
      wait_for([&] { return fs::exists(socket) || !munged.alive(); }, 20) && munged.alive();
  REQUIRE_MESSAGE(munge_up, "munged did not start: " << slurp(tmp / "munge/munged.log"));

  // The node line from `slurmd -C` (this machine's CPUs and memory), named after this host.
  const auto node = run({"/usr/sbin/slurmd", "-C"});
  REQUIRE(node.status == 0);
  const std::string node_line = node.out.substr(0, node.out.find('\n'));
  REQUIRE(node_line.rfind("NodeName=", 0) == 0);
  const std::string host = node_line.substr(9, node_line.find(' ') - 9);
  const fs::path conf = tmp / "slurm.conf";
  std::ofstream(conf) << "ClusterName=vibrocoat-test\n"
                      << "SlurmctldHost=" << host << "(127.0.0.1)\n"
                      << "SlurmUser=root\nSlurmdUser=root\n"
                      << "AuthType=auth/munge\nCredType=cred/munge\n"
                      << "AuthInfo=socket=" << socket << "\n"
                      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                      << "JobAcctGatherType=jobacct_gather/none\n"
                      << "AccountingStorageType=accounting_storage/none\n"
                      << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
                      << "MailProg=/bin/true\nReturnToService=2\n"
                      << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
                      << "StateSaveLocation=" << (tmp / "state").string() << "\n"
                      << "SlurmdSpoolDir=" << (tmp / "spool").string() << "\n"
                      << "SlurmctldPidFile=" << (tmp / "slurmctld.pid").string() << "\n"
                      << "SlurmdPidFile=" << (tmp / "slurmd.pid").string() << "\n"
                      << "SlurmctldLogFile=" << (tmp / "slurmctld.log").string() << "\n"
                      << "SlurmdLogFile=" << (tmp / "slurmd.log").string() << "\n"
                      << node_line << " NodeAddr=127.0.0.1 State=UNKNOWN\n"
                      << "PartitionName=sweep Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
  ::setenv("SLURM_CONF", conf.c_str(), 1);  // for the daemons, sbatch, squeue and the job tasks
  Daemon slurmctld({"/usr/sbin/slurmctld", "-D", "-f", conf.string()});
  Daemon slurmd({"/usr/sbin/slurmd", "-D", "-f", conf.string(), "-N", host});
  const bool idle = wait_for([&] {
    const auto s = run({"/usr/bin/sinfo", "-h", "-o", "%T"}, 10);
    return s.status == 0 && s.out.find("idle") != std::string::npos;
  }, 30);
  REQUIRE_MESSAGE(idle, "the node did not become idle; slurmctld.log:\n"
                            << slurp(tmp / "slurmctld.log") << "\nslurmd.log:\n"
                            << slurp(tmp / "slurmd.log"));

  const fs::path scene = tmp / "trajectory.toml";
  std::ofstream(scene) << "kind = \"trajectory\"\nmu = inf\nt_end = 0.2\n";
  const fs::path local = tmp / "local", cluster = tmp / "cluster";
  const auto l = run(sweep_args(scene, local), 120);
  REQUIRE_MESSAGE(l.status == 0, l.err);

  auto print = sweep_args(scene, cluster);
  print.push_back("--print-sbatch");
  const auto script = run(print);
  REQUIRE_MESSAGE(script.status == 0, script.err);
  CHECK(script.out.find("#SBATCH --array=0-5\n") != std::string::npos);
  std::ofstream(tmp / "sweep.sbatch") << script.out;
  const auto submit = run({"/usr/bin/sbatch", "--parsable", (tmp / "sweep.sbatch").string()});
  REQUIRE_MESSAGE(submit.status == 0, submit.err);
  const std::string job = submit.out.substr(0, submit.out.find_first_of(";\n"));
  const bool ended = wait_for([&] {
    const auto q = run({"/usr/bin/squeue", "-h", "-j", job, "-o", "%i %T"}, 10);
    return q.status == 0 && q.out.find_first_not_of(" \n") == std::string::npos;
  }, 120);
  REQUIRE_MESSAGE(ended, "the array did not finish in 120 s; slurmctld.log:\n"
                             << slurp(tmp / "slurmctld.log"));

  std::string task_logs;
  for (int i = 0; i < 6; ++i)
    task_logs += slurp(cluster / "slurm" / (job + "_" + std::to_string(i) + ".out"));
  const auto m = run({vibrocoat::testing::vibrocoat_bin(), "sweep", "--merge", cluster.string()});
  REQUIRE_MESSAGE(m.status == 0, m.err << "\ntask logs:\n" << task_logs);
  CHECK(slurp(cluster / "merged.csv") == slurp(local / "merged.csv"));
  // Every point ran in its own array task: task i (shard i/6) ran point i.
  std::istringstream runs(slurp(cluster / "runs.csv"));
  std::string line;
  std::getline(runs, line);
  int rows = 0;
  const std::string job_cell = ',' + job + ',';
  for (; std::getline(runs, line); ++rows) {
    const std::string shard_cell = fmt::format(",{}/6,", rows);
    CHECK(line.find(shard_cell) != std::string::npos);
    CHECK(line.find(job_cell) != std::string::npos);
  }
  CHECK(rows == 6);
}

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int rc = context.run();
  if (context.shouldExit() || rc != 0) return rc;
  return g_skipped ? 77 : 0;
}
