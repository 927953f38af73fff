// How many islands one server can serve: 1 to 256 simulated islands sync with a real cgpip sync server over
// Cyclone DDS on the loopback interface. The server runs in a forked child (a process of its own, as `cgpip
// server` is) with a real job coordinator on the reference images (weizmann_horse, 10 images at 320x240), which
// re-evaluates every claimed improvement. Each simulated island is a thread with its own DdsSyncClient, all of
// them in this one process through its one DdsSyncChannel (as the islands of a `cgpip island` process), that syncs
// at the rate of a real island (10 generations of 4 evaluations at --island-rate evaluations per second, with
// jitter) and claims an improvement on a share of its syncs:
//   - realistic: --claim-share of the syncs (5% by default) claim;
//   - stress: every sync claims.
// A claim carries a random genome made for it, which the server has not seen (so neither its program memo nor,
// for most of the program, its node cache can answer), and a fitness better than the job's best, so the server
// verifies it; it is then rejected as false, which costs what an accepted claim costs, apart from the store
// write. A real island's claim is a program better than any the job has seen, so it is new to the server as well.
// Other syncs offer a worse genome and get the job's best back, as a real island's would.
//
// Per point: syncs served per second, the server's seconds of verification per second of wall time, the islands'
// sync round-trip times (p50 and p99), the server process's CPU (cores busy) and resident memory.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/peer_limit.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/loopback_domain.hpp"

using namespace cgpip;
using Clock = std::chrono::steady_clock;

namespace {

// What the server child reports when asked through its pipe.
struct ServerFigures {
  std::uint64_t served = 0, rejected_claims = 0, refused_senders = 0;
  double verification_seconds = 0;
};

// The server: a job coordinator behind a DdsSyncServer, until its command pipe closes. Each byte read is a
// request for its figures.
[[noreturn]] void serve(const Dataset& d, int domain, std::size_t workers, int commands, int answers) {
  std::cerr.rdbuf(nullptr);  // every claim here is rejected as false, and each would be logged
  const dds_entity_t dom = transport::create_loopback_domain(domain);
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  JobCoordinator job(d.train, {}, FitnessType::mcc, StopCriteria{-1.0, 0, 0});
  Rng rng(99);
  job.resume(random_genome(kDefaultGraphLength, static_cast<int>(d.plane_count()), rng), 0, 0);
  {
    // The simulated islands' claims are random genomes, so all of them are false, and the default rule would
    // pause their process after 3 of them. Verifying a false claim costs what verifying a true one does; the
    // bench measures honest islands, so nobody is paused for false claims here. The other limits stay.
    PeerRule honest;
    honest.strikes = std::numeric_limits<std::uint32_t>::max();
    transport::DdsSyncServer server(
        participant, [&](std::int64_t id) -> Coordinator* { return id == 1 ? &job : nullptr; }, 0, workers, honest);
    char c;
    while (read(commands, &c, 1) == 1) {
      const JobSnapshot s = job.snapshot();
      const ServerFigures f{server.served(), s.rejected_claims, server.refused_senders(), s.verification_seconds};
      if (write(answers, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) break;
    }
  }
  dds_delete(dom);
  _exit(0);
}

struct ProcessFigures {
  double cpu_seconds = 0, rss_mib = 0;
};

ProcessFigures process_figures(pid_t pid) {
  ProcessFigures f;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), {});
  // Fields 14 and 15 (utime, stime) come after the command name, which ends at the last ')'.
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  f.cpu_seconds = (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) f.rss_mib = std::stod(line.substr(6)) / 1024.0;
  return f;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

struct Point {
  int islands = 0;
  double claim_share = 0;
  double syncs_per_second = 0, verification_share = 0, p50_ms = 0, p99_ms = 0, server_cores = 0, rss_mib = 0,
         island_cores = 0;
  std::uint64_t timeouts = 0, claims = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Server capacity: simulated islands syncing with one cgpip sync server over loopback DDS"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/weizmann_horse";
  std::vector<int> counts = {1, 4, 16, 64, 128, 256};
  double island_rate = 250, claim_share = 0.05, seconds = 8;
  int domain = 72;
  std::vector<std::size_t> worker_counts = {1, std::max(1u, std::thread::hardware_concurrency())};
  app.add_option("--dataset", dataset, "Dataset folder")->capture_default_str();
  app.add_option("--islands", counts, "Island counts to measure")->capture_default_str();
  app.add_option("--island-rate", island_rate, "Evaluations per second of one simulated island")->capture_default_str();
  app.add_option("--claim-share", claim_share, "Share of syncs that claim an improvement (realistic setting)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--seconds", seconds, "Measured seconds per point")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--workers", worker_counts, "Sync workers of the server, one server per count")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);
  LoadOptions load;
  load.resize = cv::Size(320, 240);
  load.train_count = 10;
  const Dataset d = load_dataset(dataset, load);
  const double interval_ms = 1000.0 * 40.0 / island_rate;
  std::printf("workload: %s, 10 images at 320x240; islands sync every %.0f ms (40 evaluations at %.0f/s)\n",
              dataset.c_str(), interval_ms, island_rate);
  std::printf("machine: %u hardware threads shared by the server and the simulated islands; %.0f s per point\n\n",
              std::thread::hardware_concurrency(), seconds);

  // What syncs that claim nothing offer: the server only compares their fitness.
  Rng pool_rng(7);
  std::vector<Genome> pool;
  for (int i = 0; i < 64; ++i)
    pool.push_back(random_genome(kDefaultGraphLength, static_cast<int>(d.plane_count()), pool_rng));
  // Every claim's genome is new to the server, which lives through all the points of a worker count: each
  // simulated island of each point draws its own from a stream of its own.
  std::uint64_t point_index = 0;

  std::vector<Point> points;
  for (const std::size_t workers : worker_counts) {
    std::printf("server with %zu sync worker%s\n", workers, workers == 1 ? "" : "s");
    int commands[2], answers[2];
    if (pipe(commands) != 0 || pipe(answers) != 0) return 1;
    const pid_t server = fork();
    if (server == 0) {
      close(commands[1]);
      close(answers[0]);
      serve(d, domain, workers, commands[0], answers[1]);
    }
    close(commands[0]);
    close(answers[1]);
    // Made after the fork and deleted before the next one: a child must not inherit a running DDS.
    const dds_entity_t dom = transport::create_loopback_domain(domain);
    const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
    auto channel = std::make_shared<transport::DdsSyncChannel>(participant);
    const auto ask = [&] {
      ServerFigures f;
      const char c = 'r';
      if (write(commands[1], &c, 1) != 1 || read(answers[0], &f, sizeof f) != static_cast<ssize_t>(sizeof f))
        throw std::runtime_error("the server process does not answer");
      return f;
    };
    std::printf("%8s %8s | %10s %10s %9s %9s %10s %9s %9s | %9s\n", "islands", "claims", "syncs/s", "verify/s",
                "p50 ms", "p99 ms", "srv cores", "srv MiB", "timeouts", "isl cores");
    for (const double share : {claim_share, 1.0}) {
      for (const int n : counts) {
        ++point_index;
        std::atomic<bool> measuring{false}, stop{false};
        std::atomic<std::size_t> next_genome{0};
        std::vector<std::vector<double>> rtts(static_cast<std::size_t>(n));
        std::vector<std::uint64_t> synced(static_cast<std::size_t>(n), 0), timeouts(static_cast<std::size_t>(n), 0),
            claims(static_cast<std::size_t>(n), 0);
        std::vector<std::thread> islands;
        for (int k = 0; k < n; ++k) {
          islands.emplace_back([&, k] {
            transport::DdsSyncClient client(channel, 1, std::chrono::milliseconds(5000));
            client.wait_for_server(std::chrono::seconds(10));
            std::mt19937_64 rng(static_cast<std::uint64_t>(k) + 1);
            Rng claims_rng = Rng::derive(point_index, static_cast<std::uint64_t>(k));
            std::uniform_real_distribution<double> jitter(0.5, 1.5), coin(0.0, 1.0);
            const std::string id = "sim-" + std::to_string(k);
            // Start spread over one interval, as islands that joined at different times are.
            std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(interval_ms * coin(rng)));
            while (!stop.load()) {
              const bool claim = coin(rng) < share;
              SyncRequest r{id,
                            claim ? random_genome(kDefaultGraphLength, static_cast<int>(d.plane_count()), claims_rng)
                                  : pool[next_genome++ % pool.size()],
                            claim ? 0.0 : 1.0, 40};
              const auto t0 = Clock::now();
              const SyncReply reply = client.sync(r);
              const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
              if (measuring.load()) {
                rtts[static_cast<std::size_t>(k)].push_back(ms);
                ++synced[static_cast<std::size_t>(k)];
                claims[static_cast<std::size_t>(k)] += claim;
                timeouts[static_cast<std::size_t>(k)] += !reply.answered;
              }
              std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(interval_ms * jitter(rng)));
            }
          });
        }
        // Let every island join and reach its rhythm, then measure.
        std::this_thread::sleep_for(std::chrono::duration<double>(std::max(2.0, interval_ms * 3 / 1000)));
        const ServerFigures s0 = ask();
        const ProcessFigures p0 = process_figures(server), i0 = process_figures(getpid());
        const auto t0 = Clock::now();
        measuring = true;
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
        measuring = false;
        const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
        const ServerFigures s1 = ask();
        const ProcessFigures p1 = process_figures(server), i1 = process_figures(getpid());
        stop = true;
        for (std::thread& t : islands) t.join();

        Point p;
        p.islands = n;
        p.claim_share = share;
        std::vector<double> all;
        std::uint64_t count = 0;
        for (int k = 0; k < n; ++k) {
          all.insert(all.end(), rtts[static_cast<std::size_t>(k)].begin(), rtts[static_cast<std::size_t>(k)].end());
          count += synced[static_cast<std::size_t>(k)];
          p.timeouts += timeouts[static_cast<std::size_t>(k)];
          p.claims += claims[static_cast<std::size_t>(k)];
        }
        p.syncs_per_second = static_cast<double>(count) / wall;
        p.verification_share = (s1.verification_seconds - s0.verification_seconds) / wall;
        p.p50_ms = percentile(all, 0.5);
        p.p99_ms = percentile(all, 0.99);
        p.server_cores = (p1.cpu_seconds - p0.cpu_seconds) / wall;
        p.island_cores = (i1.cpu_seconds - i0.cpu_seconds) / wall;
        p.rss_mib = p1.rss_mib;
        points.push_back(p);
        std::printf("%8d %7.0f%% | %10.1f %10.2f %9.1f %9.1f %10.2f %9.1f %9llu | %9.2f\n", n, 100 * share,
                    p.syncs_per_second, p.verification_share, p.p50_ms, p.p99_ms, p.server_cores, p.rss_mib,
                    static_cast<unsigned long long>(p.timeouts), p.island_cores);
        std::fflush(stdout);
        if (s1.refused_senders > s0.refused_senders) {
          // A refused request is answered by nobody: its timeout would pass for the server's limit.
          std::fprintf(stderr,
                       "bench_server_capacity: the server refused %llu requests of the simulated islands by "
                       "its peer limits (peer_limit.hpp); these figures are not its capacity\n",
                       static_cast<unsigned long long>(s1.refused_senders - s0.refused_senders));
          return 1;
        }
      }
    }
    channel.reset();  // its reader and thread go before their participant
    dds_delete(participant);
    dds_delete(dom);
    close(commands[1]);
    int status = 0;
    waitpid(server, &status, 0);
    close(answers[0]);
    std::printf("\n");
  }
  std::printf(
      "\n  syncs/s: answered syncs per second; verify/s: server seconds spent verifying per second (1.0 = one core\n"
      "  verifying all the time); srv cores: the server process's CPU time per second; timeouts: syncs with no answer\n"
      "  within 5 s; isl cores: the same for the process of the simulated islands. Offered load: %.1f syncs/s per\n"
      "  island.\n",
      1000.0 / interval_ms);
  return 0;
}
