// The cluster as real processes on this machine (`cgpip server`, `cgpip island`, `cgpip status` over DDS on
// the loopback interface), measured side by side in one run:
//   (a) evaluations per second of a fresh job on 1 island process (one thread) over a fixed wall time, against
//       a fresh job with the same settings on 2 island processes over as many evaluations, from the jobs'
//       evaluations in `status --json`;
//   (b) the time from SIGKILL of an island process to the server dropping its island from the job
//       (`status --json` polled every 100 ms), with what the server logged about it.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cgpip/process/child_process.hpp"

namespace fs = std::filesystem;
using Process = cgpip::ChildProcess;
using cgpip::run_child;
using Clock = std::chrono::steady_clock;

namespace {

// The processes' databases, scenes and logs, removed at the end.
struct WorkDir {
  fs::path path;
  WorkDir() {
    std::string name = (fs::temp_directory_path() / "cgpip_bench_cluster_XXXXXX").string();
    if (!::mkdtemp(name.data()))
      throw std::runtime_error("cannot make a folder in " + fs::temp_directory_path().string());
    path = name;
  }
  ~WorkDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Bench {
  std::string cgpip = std::string(CGPIP_BINARY_DIR) + "/cli/cgpip";
  int domain = 72;
  fs::path dir;

  fs::path security;  // a scripts/pki.sh folder with principals srv, isl and alice; empty: none

  std::vector<std::string> cmd(std::vector<std::string> args) const {
    const std::string principal = args[0] == "server" ? "srv" : args[0] == "island" ? "isl" : "alice";
    args.insert(args.begin(), cgpip);
    args.insert(args.end(), {"--domain", std::to_string(domain), "--loopback"});
    if (!security.empty()) args.insert(args.end(), {"--security", (security / principal).string()});
    return args;
  }
  Process island(const std::string& name) const {
    return Process(cmd({"island", "--threads", "1", "--cache-mb", "256", "--name", name}), dir / (name + ".out"),
                   dir / (name + ".err"));
  }
  // The job's entry in `status --json`, or nullopt when the command fails.
  std::optional<nlohmann::json> job(std::int64_t id) const {
    const auto r = run_child(cmd({"status", std::to_string(id), "--json"}), dir, 30);
    if (r.status != 0) return std::nullopt;
    try {
      for (const auto& j : nlohmann::json::parse(r.out))
        if (j.value("id", std::int64_t{-1}) == id) return j;
    } catch (const nlohmann::json::exception&) {}
    return std::nullopt;
  }
  std::int64_t submit(const std::string& name, double time_limit) const {
    const auto r = run_child(cmd({"submit", (dir / "scenes").string(), "--name", name, "--max-evals", "1000000000",
                                  "--time-limit", std::to_string(time_limit), "--seed", "7", "--timeout", "30"}),
                             dir, 60);
    if (r.status != 0) throw std::runtime_error("cgpip submit failed: " + r.out + r.err);
    return std::stoll(r.out);
  }
  void cancel(std::int64_t id) const { run_child(cmd({"cancel", std::to_string(id)}), dir, 30); }
};

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::size_t island_count(const nlohmann::json& job) { return job.contains("islands") ? job["islands"].size() : 0; }

bool has_island(const nlohmann::json& job, const std::string& prefix) {
  if (job.contains("islands"))
    for (const auto& i : job["islands"])
      if (i.get<std::string>().rfind(prefix, 0) == 0) return true;
  return false;
}

// User + system CPU seconds of a process so far, from /proc.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  double ticks = 0;
  for (int k = 3; k <= 15 && rest >> field; ++k)
    if (k >= 14) ticks += std::stod(field);
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// Waits until the job has `islands` islands and evaluations; returns its evaluations then.
std::uint64_t started(const Bench& b, std::int64_t id, std::size_t islands) {
  const auto t_wait = Clock::now();
  for (;;) {
    if (since(t_wait) > 120) throw std::runtime_error("the job never got its islands");
    if (auto j = b.job(id); j && island_count(*j) == islands && (*j)["evaluations"].get<std::uint64_t>() > 0)
      return (*j)["evaluations"].get<std::uint64_t>();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

std::string lines_with(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(what) != std::string::npos) out += "    server: " + line + "\n";
  return out;
}

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{
      "The cluster as processes: throughput of 1 against 2 island processes, and time to notice a killed island"};
  Bench b;
  double seconds = 30;
  int repeats = 3;
  double island_timeout = 0;
  app.add_option("--cgpip", b.cgpip, "The cgpip binary")->capture_default_str();
  app.add_option("--seconds", seconds, "Wall time of the one-process throughput run")->capture_default_str();
  app.add_option("--domain", b.domain, "DDS domain id (loopback only)")->capture_default_str();
  app.add_option("--repeats", repeats, "Island kills to time")->capture_default_str();
  app.add_option("--island-timeout", island_timeout, "Passed to `cgpip server` (0: its default)")
      ->capture_default_str();
  app.add_option("--security", b.security,
                 "Run every process with DDS Security: a folder of `scripts/pki.sh DIR --server srv --island isl "
                 "--user alice`");
  CLI11_PARSE(app, argc, argv);

  const WorkDir tmp;
  b.dir = tmp.path;
  if (run_child({b.cgpip, "demo-scenes", "--out", (b.dir / "scenes").string(), "--train", "10", "--validation", "4"},
                b.dir)
          .status != 0) {
    std::fprintf(stderr, "cgpip demo-scenes failed\n");
    return 1;
  }
  std::vector<std::string> server_args = b.cmd({"server", "--db", (b.dir / "jobs.db").string()});
  if (island_timeout > 0) server_args.insert(server_args.end(), {"--island-timeout", std::to_string(island_timeout)});
  Process server(server_args, b.dir / "server.out", b.dir / "server.err");
  std::printf(
      "workload: demo scenes, 10 training images at 320x240, graph length 50, MCC; one job at a time;\n"
      "processes on the loopback interface, DDS domain %d, %u cores, %s\n\n",
      b.domain, std::thread::hardware_concurrency(),
      b.security.empty() ? "no DDS Security" : ("DDS Security (" + b.security.string() + ")").c_str());

  // (a) Throughput. An evaluation costs more as a job's programs grow, so both runs are measured over the same
  // stretch of evolution: a fresh job on one island process for `seconds`, then a fresh job with the same
  // settings on two processes until it has done as many evaluations.
  std::printf(
      "(a) evaluations/s of a fresh job: 1 island process for %.0f s after its first evaluations, then 2\n"
      "    island processes over as many evaluations:\n",
      seconds);
  Process one = b.island("one-");
  const std::int64_t job1 = b.submit("one-process", seconds + 120);
  const std::uint64_t a0 = started(b, job1, 1);
  // Sampled once a second in both runs: each `cgpip status` costs CPU that the islands would otherwise use.
  auto t0 = Clock::now();
  double cpu0 = cpu_seconds(server.pid()), islands0 = cpu_seconds(one.pid());
  std::uint64_t evaluations = 0;
  while (since(t0) < seconds) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    if (auto j = b.job(job1)) evaluations = (*j)["evaluations"].get<std::uint64_t>() - a0;
  }
  const double t1 = since(t0), cpu1 = cpu_seconds(server.pid()) - cpu0, islands1 = cpu_seconds(one.pid()) - islands0;
  b.cancel(job1);
  const double r1 = static_cast<double>(evaluations) / t1;
  std::printf(
      "  1 process:   %llu evaluations in %.1f s = %.0f/s (CPU: islands %.0f%%, server %.0f%%; %.0f per island CPU "
      "s)\n",
      static_cast<unsigned long long>(evaluations), t1, r1, 100 * islands1 / t1, 100 * cpu1 / t1,
      static_cast<double>(evaluations) / islands1);

  Process two = b.island("two-");
  const std::int64_t job = b.submit("two-processes", 4 * seconds + 300 + repeats * 30);
  const std::uint64_t b0 = started(b, job, 2);
  t0 = Clock::now();
  cpu0 = cpu_seconds(server.pid());
  islands0 = cpu_seconds(one.pid()) + cpu_seconds(two.pid());
  // The time at which it reached `evaluations`, interpolated between the samples around it.
  std::uint64_t done = 0, before = 0;
  double t_before = 0, t2 = 0;
  while (done < evaluations) {
    if (since(t0) > 10 * seconds + 60) throw std::runtime_error("two processes never did as many evaluations");
    std::this_thread::sleep_for(std::chrono::seconds(1));
    before = done;
    t_before = t2;
    if (auto j = b.job(job)) done = (*j)["evaluations"].get<std::uint64_t>() - b0;
    t2 = since(t0);
  }
  const double wall2 = since(t0), cpu2 = cpu_seconds(server.pid()) - cpu0,
               islands2 = cpu_seconds(one.pid()) + cpu_seconds(two.pid()) - islands0;
  t2 = t_before + (t2 - t_before) * static_cast<double>(evaluations - before) / static_cast<double>(done - before);
  done = evaluations;
  const double r2 = static_cast<double>(done) / t2;
  std::printf(
      "  2 processes: %llu evaluations in %.1f s = %.0f/s (CPU: islands %.0f%%, server %.0f%%; %.0f per island CPU "
      "s)\n",
      static_cast<unsigned long long>(done), t2, r2, 100 * islands2 / wall2, 100 * cpu2 / wall2,
      static_cast<double>(done) / (islands2 * t2 / wall2));
  std::printf("  ratio 2/1: %.2f\n\n", r2 / r1);
  two.stop(SIGTERM);

  // (b) Time to notice a killed island process.
  std::printf(
      "(b) SIGKILL of an island process until its island leaves the job in `status --json` (polled every 100 ms):\n");
  std::vector<double> times;
  for (int k = 0; k < repeats; ++k) {
    const std::string name = "victim" + std::to_string(k) + "-";
    Process victim = b.island(name);
    const auto t_join = Clock::now();
    for (;;) {
      if (since(t_join) > 60) throw std::runtime_error("the island never joined the job");
      if (auto j = b.job(job); j && has_island(*j, name)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));  // let it sync a few times
    const std::size_t log_mark = server.err().size();
    victim.signal(SIGKILL);
    const auto t_kill = Clock::now();
    victim.wait_for(10);
    for (;;) {
      if (since(t_kill) > 120) throw std::runtime_error("the server never dropped the killed island");
      const auto poll = Clock::now();
      if (auto j = b.job(job); j && !has_island(*j, name)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100) - (Clock::now() - poll));
    }
    times.push_back(since(t_kill));
    std::printf("  kill %d: %.2f s\n%s", k + 1, times.back(), lines_with(server.err().substr(log_mark), name).c_str());
  }
  std::sort(times.begin(), times.end());
  std::printf("  min %.2f s, median %.2f s, max %.2f s\n", times.front(), times[times.size() / 2], times.back());

  b.cancel(job);
  one.stop(SIGTERM);
  server.stop(SIGTERM);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cluster: %s\n", e.what());
    return 1;
  }
}
