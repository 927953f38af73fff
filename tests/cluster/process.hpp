#pragma once
// Child processes for tests and benches that run the real `cgpip` commands side by side: start one with its
// stdout and stderr in files, signal it, wait for it with a timeout. A child is killed (SIGKILL) and reaped
// when its Process goes out of scope, and also when this process dies (PR_SET_PDEATHSIG), so a failed or
// killed test leaves no server or island behind.

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cgpip::test {

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Process {
 public:
  Process() = default;
  // Starts `argv` (argv[0] is the program's path) with stdin from /dev/null and stdout and stderr
  // appended to the two files.
  Process(const std::vector<std::string>& argv, const std::filesystem::path& out, const std::filesystem::path& err)
      : out_(out), err_(err) {
    if (argv.empty()) throw std::invalid_argument("Process: no program");
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::string out_s = out.string(), err_s = err.string();
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out_s.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      const int e = ::open(err_s.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (in < 0 || o < 0 || e < 0) ::_exit(127);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Process() { kill_and_reap(); }
  Process(Process&& o) noexcept { *this = std::move(o); }
  Process& operator=(Process&& o) noexcept {
    if (this != &o) {
      kill_and_reap();
      pid_ = std::exchange(o.pid_, -1);
      status_ = std::exchange(o.status_, std::nullopt);
      out_ = std::move(o.out_);
      err_ = std::move(o.err_);
    }
    return *this;
  }

  pid_t pid() const { return pid_; }
  bool running() {
    poll();
    return pid_ > 0 && !status_;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  // The exit code, or minus the signal that ended it; nullopt when still running after `seconds`.
  std::optional<int> wait_for(double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!poll()) {
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }
  // Sends `sig` and waits; SIGKILL when it has not ended after `seconds`. Returns the exit status.
  int stop(int sig = SIGTERM, double seconds = 10.0) {
    signal(sig);
    if (auto s = wait_for(seconds)) return *s;
    signal(SIGKILL);
    return wait_for(10.0).value_or(-SIGKILL);
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }
  const std::filesystem::path& err_file() const { return err_; }

 private:
  void kill_and_reap() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait_for(10.0);
    }
  }
  bool poll() {
    if (status_) return true;
    if (pid_ <= 0) return false;
    int raw = 0;
    const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
    if (r == pid_) status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? -WTERMSIG(raw) : -1;
    else if (r < 0) status_ = -1;
    return status_.has_value();
  }

  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path out_, err_;
};

struct RunResult {
  int status = -1;  // exit code, minus the signal, or -SIGKILL after a timeout
  bool timed_out = false;
  std::string out, err;
};

// Runs `argv` to its end, killing it after `timeout` seconds; its output goes through files in `dir`.
inline RunResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                             double timeout = 60.0) {
  static int counter = 0;
  const std::string stem = "run_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto out = dir / (stem + ".out"), err = dir / (stem + ".err");
  RunResult r;
  {
    Process p(argv, out, err);
    if (auto s = p.wait_for(timeout)) {
      r.status = *s;
    } else {
      r.timed_out = true;
      r.status = p.stop(SIGKILL);
    }
  }
  r.out = slurp(out);
  r.err = slurp(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

}  // namespace cgpip::test
