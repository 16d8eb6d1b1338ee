#pragma once
// Child processes for multi-process tests: started with posix_spawn (safe in
// a process that already runs DDS threads), stdout+stderr captured, always
// stopped (SIGTERM, then SIGKILL) when the object goes away. Nothing reads
// standard input: children get /dev/null. A flexmdo service started so also
// stops when this process dies without running the destructor (a crash, an
// uncaught exception): FLEXMDO_STOP_WITH_PARENT. The kernel sends it when
// the thread that started the child ends, so start children from a thread
// that outlives them (the main thread).
#include <sys/types.h>

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace flexmdo::testing {

/// Path of an executable in build/bin ($FLEXMDO_BIN_DIR).
std::string bin(const std::string& name);

/// An empty folder of its own for this test process: TMPDIR/flexmdo-<name>-<pid>
/// (removed first if a previous run left it).
std::string fresh_temp_dir(const std::string& name);

class ChildProcess {
 public:
  /// Starts argv[0] with argv; `env` entries (NAME=value) are added to this
  /// process's environment, replacing same-named ones.
  explicit ChildProcess(std::vector<std::string> argv, std::vector<std::string> env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits until the output contains `needle`; false on timeout or exit.
  bool wait_for_output(const std::string& needle, double timeout_s);
  /// Everything printed so far.
  std::string output() const;
  /// Waits for the exit; the exit code, 128+signal when killed, -1 on timeout.
  int wait(double timeout_s);
  /// Sends a signal.
  void signal(int sig);
  /// SIGTERM, wait up to grace_s, then SIGKILL; returns the exit code.
  int stop(double grace_s = 5.0);
  pid_t pid() const { return pid_; }
  bool running();

 private:
  void read_loop();
  bool reap(bool block);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string output_;
  bool eof_ = false;
  std::thread reader_;
};

/// The CPUs this process may run on (sched_getaffinity), in increasing
/// order, as taskset takes them; empty when unreadable.
std::vector<std::string> allowed_cores();

/// User + system CPU seconds a running process has used so far (/proc/PID/stat); -1 when unreadable.
double cpu_seconds(pid_t pid);
/// Peak resident memory of a running process so far (VmHWM of /proc/PID/status) [MiB]; -1 when unreadable.
double peak_memory_mib(pid_t pid);

}  // namespace flexmdo::testing
