#pragma once
// Child processes that run side by side with their parent, as the cluster's tests and benchmark run
// servers, islands and clients of the cgpip binary: start one with its stdout and stderr in files, signal
// it, wait for it with a timeout. A child is killed (SIGKILL) and reaped when its ChildProcess goes out of
// scope, and also when the parent dies (PR_SET_PDEATHSIG), so a failed or killed parent leaves no server
// or island behind.
//
// codegen/run_process.hpp is a different tool: it runs a program to its end (the compiler, Graphviz dot)
// and returns its output, with no signals, timeouts or files.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>
#include <csignal>

namespace cgpip {

// The whole file, or an empty string when it cannot be read.
std::string read_text_file(const std::filesystem::path& file);

class ChildProcess {
 public:
  ChildProcess() = default;
  // Starts `argv` (argv[0] is the program's path) with stdin from /dev/null and stdout and stderr
  // appended to the two files.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& out,
               const std::filesystem::path& err);
  ~ChildProcess();
  ChildProcess(ChildProcess&& o) noexcept;
  ChildProcess& operator=(ChildProcess&& o) noexcept;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // The exit code, or minus the signal that ended it; nullopt when still running after `seconds`.
  std::optional<int> wait_for(double seconds);
  // Sends `sig` and waits; SIGKILL when it has not ended after `seconds`. Returns the exit status.
  int stop(int sig = SIGTERM, double seconds = 10.0);
  std::string out() const { return read_text_file(out_); }
  std::string err() const { return read_text_file(err_); }
  const std::filesystem::path& err_file() const { return err_; }

 private:
  void kill_and_reap();
  bool poll();

  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path out_, err_;
};

struct ChildResult {
  int status = -1;  // exit code, minus the signal, or -SIGKILL after a timeout
  bool timed_out = false;
  std::string out, err;
};

// Runs `argv` to its end, killing it after `timeout` seconds; its output goes through files in `dir`.
ChildResult run_child(const std::vector<std::string>& argv, const std::filesystem::path& dir, double timeout = 60.0);

}  // namespace cgpip
