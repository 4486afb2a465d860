#pragma once
// A single-node Slurm of a test's own: Debian's munge and slurm-wlm (scripts/install-deps.sh
// installs them) started as child processes with a slurm.conf in a temporary folder, and stopped
// by their process ids when the cluster object goes, also when an assertion fails or a benchmark
// stops half way. Shared by tests/sim/sweep_slurm_test.cpp and tests/sim/sweep_slurm_bench.cpp.
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_runner.hpp"
#include "sweep_output.hpp"

namespace softfinger::test {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

inline std::string last_lines(const std::string& text, std::size_t count) {
  const std::vector<std::string> lines = lines_of(text);
  std::string tail;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) tail += lines[i] + "\n";
  return tail;
}

// The program on PATH, or in the sbin folders where Debian puts the daemons; empty if none.
inline std::filesystem::path find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(std::string(path != nullptr ? path : "") + ":/usr/sbin:/sbin:/usr/bin:/bin");
  for (std::string folder; std::getline(folders, folder, ':');) {
    if (folder.empty()) continue;
    const std::filesystem::path program = std::filesystem::path(folder) / name;
    if (::access(program.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(program)) return program;
  }
  return {};
}

// This process's environment with `overrides` replacing or adding variables, as execve takes it.
inline std::vector<std::string> environment_with(const std::map<std::string, std::string>& overrides) {
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    if (overrides.count(entry.substr(0, entry.find('='))) == 0) environment.push_back(entry);
  }
  for (const auto& [name, value] : overrides) environment.push_back(name + "=" + value);
  return environment;
}

inline std::vector<char*> c_string_pointers(std::vector<std::string>& words) {
  std::vector<char*> out;
  for (std::string& word : words) out.push_back(word.data());
  out.push_back(nullptr);
  return out;
}

// TCP ports no one listens on now: bound together (so that they differ), then released for the
// daemons.
inline std::vector<int> free_ports(int count) {
  std::vector<int> sockets, ports;
  for (int i = 0; i < count; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_ANY);
    socklen_t size = sizeof address;
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) != 0)
      throw std::runtime_error("cannot find a free TCP port");
    sockets.push_back(fd);
    ports.push_back(ntohs(address.sin_port));
  }
  for (const int fd : sockets) ::close(fd);
  return ports;
}

// A single-node Slurm in `folder`: munged, slurmctld and slurmd as children of this process. The
// destructor cancels the jobs it was told of and stops the daemons by their process ids, so that
// nothing outlives a test that fails half way.
class SlurmCluster {
 public:
  explicit SlurmCluster(std::filesystem::path folder) : folder_(std::move(folder)) {}
  ~SlurmCluster() {
    cancel_jobs();
    stop();
  }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // Starts the daemons and returns once the node is idle; throws, with the daemons' logs, if a
  // program is missing or a daemon exits or the node is not idle within a minute.
  void start() {
    find_programs();
    const Clock::time_point begin = Clock::now();
    // munged refuses a socket in a folder that not everyone may pass through.
    std::filesystem::permissions(folder_, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                              std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                                              std::filesystem::perms::others_exec);
    write_munge_key();
    write_conf();
    spawn("munged", {programs_.at("munged").string(), "-F", "--key-file=" + (folder_ / "munge.key").string(),
                     "--socket=" + socket().string(), "--pid-file=" + (folder_ / "munged.pid").string(),
                     "--seed-file=" + (folder_ / "munged.seed").string(),
                     "--log-file=" + (folder_ / "munged.file.log").string()});
    wait_until("munged's socket", 30, [&] { return std::filesystem::exists(socket()); });
    spawn("slurmctld", {programs_.at("slurmctld").string(), "-D", "-f", conf().string()});
    spawn("slurmd", {programs_.at("slurmd").string(), "-D", "-f", conf().string(), "-N", "localhost"});
    wait_until("the node idle", 60, [&] {
      const CliResult sinfo = run({"sinfo", "-h", "-N", "-o", "%T"});
      return sinfo.exit_code == 0 && sinfo.out == "idle\n";
    });
    startup_s_ = seconds_since(begin);
  }

  double startup_s() const { return startup_s_; }
  // The CPUs slurm.conf gives the node: this machine's.
  static long node_cpus() { return ::sysconf(_SC_NPROCESSORS_ONLN); }
  // The programs of kPrograms that are not installed, comma separated; empty if none is missing.
  static std::string missing_programs() {
    std::string missing;
    for (const char* name : kPrograms) {
      if (!find_program(name).empty()) continue;
      if (!missing.empty()) missing += ", ";
      missing += name;
    }
    return missing;
  }
  std::map<std::string, std::string> environment() const { return {{"SLURM_CONF", conf().string()}}; }

  // A Slurm client (sinfo, squeue, scontrol, scancel, sbatch) of this cluster.
  CliResult run(std::vector<std::string> arguments) const {
    arguments[0] = programs_.at(arguments[0]).string();
    TemporaryDirectory capture;
    std::vector<std::string> variables = environment_with(environment());
    std::vector<char*> argv = c_string_pointers(arguments), envp = c_string_pointers(variables);
    const std::string out = (capture.path() / "out").string(), err = (capture.path() / "err").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("cannot run " + arguments[0] + ": " + std::strerror(spawned));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    CliResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = read_whole_file(out);
    result.err = read_whole_file(err);
    return result;
  }

  // Jobs that the destructor cancels (by id) if they are still there.
  void cancel_at_exit(const std::string& job) { jobs_.push_back(job); }
  // Forgets them once they have left the queue, so that the destructor does not ask squeue about
  // jobs that Slurm itself has forgotten since (MinJobAge, 300 s).
  void forget_ended_jobs() { jobs_.clear(); }

  // The last lines of each daemon's output, to tell why something did not happen.
  std::string logs() const {
    std::string text;
    for (const char* name : {"munged", "slurmctld", "slurmd"})
      text += std::string("--- ") + name + ":\n" + last_lines(read_whole_file(folder_ / (std::string(name) + ".log")), 15);
    return text;
  }

  // Polls `ready` every 0.1 s for at most `limit` seconds; throws with the logs when the time is
  // up or a daemon has exited (a liveness bound, not a measurement).
  void wait_until(const std::string& what, double limit, const std::function<bool()>& ready) {
    const Clock::time_point begin = Clock::now();
    while (!ready()) {
      require_daemons_running();
      if (seconds_since(begin) > limit)
        throw std::runtime_error("no " + what + " after " + std::to_string(limit) + " s\n" + logs());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

 private:
  static constexpr const char* kPrograms[] = {"munged", "slurmctld", "slurmd", "sinfo",
                                              "squeue", "scontrol", "scancel", "sbatch"};

  std::filesystem::path conf() const { return folder_ / "slurm.conf"; }
  std::filesystem::path socket() const { return folder_ / "munge.socket"; }

  void find_programs() {
    if (const std::string missing = missing_programs(); !missing.empty())
      throw std::runtime_error("Slurm is not installed here: no " + missing +
                               " (scripts/install-deps.sh installs Debian's slurm-wlm and munge)");
    for (const char* name : kPrograms) programs_[name] = find_program(name);
  }

  void write_munge_key() const {
    const std::filesystem::path key = folder_ / "munge.key";
    std::random_device random;
    std::string bytes;
    for (int i = 0; i < 1024; ++i) bytes += static_cast<char>(random() & 0xff);
    std::ofstream(key, std::ios::binary) << bytes;
    std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  }

  void write_conf() const {
    const std::vector<int> ports = free_ports(2);
    const long cpus = node_cpus();
    const long memory_mb = ::sysconf(_SC_PHYS_PAGES) / 1024 * ::sysconf(_SC_PAGESIZE) / 1024;
    std::filesystem::create_directories(folder_ / "state");
    std::filesystem::create_directories(folder_ / "spool");
    const std::string f = folder_.string();
    std::ofstream(conf()) << "ClusterName=softfinger-test\n"
                             "SlurmctldHost=localhost\n"
                             "SlurmctldPort=" << ports[0] << "\n"
                             "SlurmdPort=" << ports[1] << "\n"
                             "SlurmUser=root\n"
                             "SlurmdUser=root\n"
                             "AuthType=auth/munge\n"
                             "CredType=cred/munge\n"
                             "AuthInfo=socket=" << socket().string() << "\n"
                             "StateSaveLocation=" << f << "/state\n"
                             "SlurmdSpoolDir=" << f << "/spool\n"
                             "SlurmctldPidFile=" << f << "/slurmctld.pid\n"
                             "SlurmdPidFile=" << f << "/slurmd.pid\n"
                             "SlurmctldLogFile=" << f << "/slurmctld.file.log\n"
                             "SlurmdLogFile=" << f << "/slurmd.file.log\n"
                             "ProctrackType=proctrack/linuxproc\n"
                             "TaskPlugin=task/none\n"
                             "SelectType=select/cons_tres\n"
                             "SelectTypeParameters=CR_CPU_Memory\n"
                             "JobAcctGatherType=jobacct_gather/none\n"
                             "AccountingStorageType=accounting_storage/none\n"
                             "JobCompType=jobcomp/none\n"
                             "MpiDefault=none\n"
                             "MailProg=/bin/true\n"
                             // The node comes up idle, and is not drained for hardware that differs
                             // from its line (sockets and cores are left to Slurm).
                             "ReturnToService=2\n"
                             "SlurmdParameters=config_overrides\n"
                             "SchedulerParameters=sched_interval=1\n"
                             "NodeName=localhost NodeAddr=127.0.0.1 CPUs=" << cpus << " RealMemory=" << memory_mb
                          << " State=UNKNOWN\n"
                             "PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  }

  // Starts a daemon, its output in NAME.log. It gets SIGTERM if this process dies first (a test
  // killed by a time-out), so that no daemon is left behind then either.
  void spawn(const std::string& name, std::vector<std::string> arguments) {
    std::vector<std::string> variables = environment_with(environment());
    std::vector<char*> argv = c_string_pointers(arguments), envp = c_string_pointers(variables);
    const std::string log = (folder_ / (name + ".log")).string();
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {  // only async-signal-safe calls from here to exec
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), in = ::open("/dev/null", O_RDONLY);
      if (out < 0 || in < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
          ::dup2(out, STDERR_FILENO) < 0 || ::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent)
        ::_exit(127);
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    }
    if (pid < 0) throw std::runtime_error("cannot start " + name + ": " + std::strerror(errno));
    daemons_.emplace_back(name, pid);
  }

  void require_daemons_running() {
    for (auto it = daemons_.begin(); it != daemons_.end(); ++it) {
      int status = 0;
      if (::waitpid(it->second, &status, WNOHANG) == it->second) {
        const std::string name = it->first;
        daemons_.erase(it);
        throw std::runtime_error(name + " exited (status " + std::to_string(status) + ")\n" + logs());
      }
    }
  }

  void cancel_jobs() {
    if (jobs_.empty() || daemons_.size() < 3) return;
    std::vector<std::string> scancel{"scancel"};
    scancel.insert(scancel.end(), jobs_.begin(), jobs_.end());
    std::string list;
    for (const std::string& job : jobs_) {
      if (!list.empty()) list += ",";
      list += job;
    }
    try {
      if (run({"squeue", "-h", "-j", list}).out.empty()) return;  // all done
      run(scancel);
      wait_until("end of the cancelled jobs", 30, [&] { return run({"squeue", "-h", "-j", list}).out.empty(); });
    } catch (const std::exception& e) {
      std::cerr << "cancelling the jobs: " << e.what() << "\n";
    }
  }

  // SIGTERM to each daemon by its process id, the last started first; SIGKILL to one that has not
  // exited 30 s later.
  void stop() {
    for (auto it = daemons_.rbegin(); it != daemons_.rend(); ++it) {
      const pid_t pid = it->second;
      ::kill(pid, SIGTERM);
      const Clock::time_point begin = Clock::now();
      int status = 0;
      while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (seconds_since(begin) > 30) {
          std::cerr << it->first << " (" << pid << ") did not stop on SIGTERM: killed\n";
          ::kill(pid, SIGKILL);
          ::waitpid(pid, &status, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    daemons_.clear();
  }

  std::filesystem::path folder_;
  std::map<std::string, std::filesystem::path> programs_;
  std::vector<std::pair<std::string, pid_t>> daemons_;
  std::vector<std::string> jobs_;
  double startup_s_ = 0.0;
};

}  // namespace softfinger::test
