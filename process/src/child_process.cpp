#include "cgpip/process/child_process.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cgpip {

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& out,
                           const std::filesystem::path& err)
    : out_(out), err_(err) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: no program");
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

ChildProcess::~ChildProcess() { kill_and_reap(); }

ChildProcess::ChildProcess(ChildProcess&& o) noexcept { *this = std::move(o); }

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this != &o) {
    kill_and_reap();
    pid_ = std::exchange(o.pid_, -1);
    status_ = std::exchange(o.status_, std::nullopt);
    out_ = std::move(o.out_);
    err_ = std::move(o.err_);
  }
  return *this;
}

bool ChildProcess::running() {
  poll();
  return pid_ > 0 && !status_;
}

void ChildProcess::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

std::optional<int> ChildProcess::wait_for(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

int ChildProcess::stop(int sig, double seconds) {
  signal(sig);
  if (auto s = wait_for(seconds)) return *s;
  signal(SIGKILL);
  return wait_for(10.0).value_or(-SIGKILL);
}

void ChildProcess::kill_and_reap() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait_for(10.0);
  }
}

bool ChildProcess::poll() {
  if (status_) return true;
  if (pid_ <= 0) return false;
  int raw = 0;
  const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
  if (r == pid_)
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? -WTERMSIG(raw) : -1;
  else if (r < 0)
    status_ = -1;
  return status_.has_value();
}

ChildResult run_child(const std::vector<std::string>& argv, const std::filesystem::path& dir, double timeout) {
  // Threads of one process may run children at once; each gets its own files.
  static std::atomic<int> counter{0};
  const std::string stem = "run_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto out = dir / (stem + ".out"), err = dir / (stem + ".err");
  ChildResult r;
  {
    ChildProcess p(argv, out, err);
    if (auto s = p.wait_for(timeout)) {
      r.status = *s;
    } else {
      r.timed_out = true;
      r.status = p.stop(SIGKILL);
    }
  }
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

}  // namespace cgpip
