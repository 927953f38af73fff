#pragma once
// What the evaluation benchmarks share: a coordinator that only counts a budget, and a run in a forked child of
// its own, so that each configuration starts from a fresh heap, sets its own allocator and reports its own CPU
// time and peak memory.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cgpip/island/coordinator.hpp"
#include "cgpip/island/image_memory.hpp"

namespace cgpip::bench {

// Lets each island run exactly its own budget and never hands out individuals: a pure throughput
// measurement, free of the interleaving of real syncs.
class BudgetCoordinator : public Coordinator {
 public:
  explicit BudgetCoordinator(std::uint64_t per_island) : budget_(per_island) {}
  SyncReply sync(const SyncRequest& r) override {
    std::lock_guard lock(mutex_);
    SyncReply reply;
    reply.stop = (used_[r.island] += r.new_evaluations) >= budget_;
    return reply;
  }

 private:
  std::uint64_t budget_;
  std::mutex mutex_;
  std::map<std::string, std::uint64_t> used_;
};

// User + system time of this process so far.
inline double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto secs = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return secs(usage.ru_utime) + secs(usage.ru_stime);
}

// Runs `run` (returning a T, plain data with the members cpu_seconds and peak_rss_mib, which this sets) in a
// forked child, with freed image memory kept or glibc's defaults, and hands its result back through a pipe.
template <class T, class Run>
T in_child(bool keep_memory, const std::string& name, Run run) {
  static_assert(std::is_trivially_copyable_v<T>);
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    close(fds[0]);
    if (keep_memory) keep_freed_image_memory();
    const double cpu0 = cpu_seconds();
    T m = run();
    m.cpu_seconds = cpu_seconds() - cpu0;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    m.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
    const bool ok = write(fds[1], &m, sizeof m) == static_cast<ssize_t>(sizeof m);
    _exit(ok ? 0 : 1);
  }
  close(fds[1]);
  T m{};
  const ssize_t got = read(fds[0], &m, sizeof m);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  if (got != static_cast<ssize_t>(sizeof m) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the run of '" + name + "' failed");
  return m;
}

}  // namespace cgpip::bench
