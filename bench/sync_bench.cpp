// The cost of the thesis' sync (every 10 generations) on the engine's workload: one island, one seed, the
// same number of generations, run three ways in one process:
//   - never syncing;
//   - syncing with a local job coordinator (which re-evaluates each claimed improvement);
//   - syncing with the same coordinator behind a DDS server, over Cyclone DDS on the loopback interface;
//   - with --security, the same over DDS Security (authenticated, data encrypted), on the next domain id.
// With one island the server never holds a better individual, so all three follow the same lineage and
// the differences are the sync's alone.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <thread>
#include <utility>

#include <dds/dds.h>
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/island/island.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/loopback_domain.hpp"
#include "cgpip/transport/security.hpp"

using namespace cgpip;

namespace {

class NeverSync : public Coordinator {
 public:
  SyncReply sync(const SyncRequest&) override { return {}; }
};

struct Run {
  double seconds = 0;
  IslandReport report;
};

Run run(std::span<const Sample> train, Coordinator& c, std::uint64_t seed, std::uint64_t generations, bool syncs) {
  Evaluator evaluator(train, FitnessType::mcc, EvaluatorOptions{true, std::size_t{512} << 20});
  IslandSettings s;
  if (!syncs) {
    s.sync_interval = static_cast<int>(generations) + 1;
    s.max_generations = generations;
  }
  Island island("island-0", evaluator, c, Rng::derive(seed, 0), s);
  const auto t0 = std::chrono::steady_clock::now();
  Run r;
  r.report = island.run();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

struct DdsRun {
  Run run;
  std::uint64_t served = 0, timeouts = 0;
};

// The island and the server in two participants of one process. Secured, both use `security`: Cyclone
// checks a process's participants of one domain against the first one's permissions (a --bench principal).
DdsRun run_over_dds(std::span<const Sample> train, std::uint64_t budget, std::uint64_t seed, std::uint64_t generations,
                    dds_domainid_t domain, const std::optional<std::filesystem::path>& security) {
  const dds_entity_t dom = transport::create_loopback_domain(domain);
  const dds_entity_t server_side = transport::create_participant(domain, security);
  const dds_entity_t island_side = transport::create_participant(domain, security);
  JobCoordinator remote(train, {}, FitnessType::mcc, StopCriteria{-1.0, budget, 0});
  DdsRun r;
  {
    transport::DdsSyncServer server(server_side, [&](std::int64_t) -> Coordinator* { return &remote; });
    transport::DdsSyncClient client(island_side, 1, std::chrono::milliseconds(5000));
    client.wait_for_server(std::chrono::seconds(security ? 20 : 5));
    r.run = run(train, client, seed, generations, true);
    r.served = server.served();
    r.timeouts = client.timeouts();
  }
  dds_delete(dom);
  return r;
}

// Round trips of a sync that carries a genome but claims nothing better, so the coordinator does no
// evaluation: what the transport costs. The plain and the secured domain are timed in alternating blocks, so
// that the machine's drift falls on both alike. Returns the mean milliseconds of each.
std::pair<double, double> round_trips(const Genome& genome, int blocks, int per_block, dds_domainid_t plain_domain,
                                      const std::filesystem::path& security) {
  struct Side {
    dds_entity_t dom, server_side, island_side;
    NeverSync coordinator;
    std::unique_ptr<transport::DdsSyncServer> server;
    std::unique_ptr<transport::DdsSyncClient> client;
    double seconds = 0;
    Side(dds_domainid_t d, const std::optional<std::filesystem::path>& sec)
        : dom(transport::create_loopback_domain(d)),
          server_side(transport::create_participant(d, sec)),
          island_side(transport::create_participant(d, sec)) {
      server = std::make_unique<transport::DdsSyncServer>(
          server_side, [this](std::int64_t) -> Coordinator* { return &coordinator; });
      client = std::make_unique<transport::DdsSyncClient>(island_side, 1, std::chrono::milliseconds(5000));
      client->wait_for_server(std::chrono::seconds(20));
    }
    ~Side() {
      client.reset();
      server.reset();
      dds_delete(dom);
    }
  };
  Side plain(plain_domain, std::nullopt), secured(plain_domain + 1, security);
  const SyncRequest request{"island-0", genome, 1.0, 1};
  for (int b = 0; b < blocks; ++b)
    for (Side* side : {&plain, &secured}) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < per_block; ++k) side->client->sync(request);
      side->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  const double n = static_cast<double>(blocks) * per_block;
  return {1000 * plain.seconds / n, 1000 * secured.seconds / n};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sync overhead: one island never syncing, syncing locally, and syncing over DDS"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/weizmann_horse";
  std::uint64_t generations = 500, seed = 2;
  int domain = 71;
  app.add_option("--dataset", dataset, "Dataset folder")->capture_default_str();
  app.add_option("--generations", generations, "Generations per run (a multiple of 10)")->capture_default_str();
  app.add_option("--seed", seed, "Seed")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id for the loopback run (and the next one for --security)")
      ->capture_default_str();
  std::string security;
  app.add_option("--security", security,
                 "Also sync over DDS Security, as this principal (a folder of `scripts/pki.sh OUT --bench NAME`)");
  CLI11_PARSE(app, argc, argv);
  generations = std::max<std::uint64_t>(10, generations / 10 * 10);
  cv::setNumThreads(1);
  LoadOptions load;
  load.resize = cv::Size(320, 240);
  load.train_count = 10;
  const Dataset d = load_dataset(dataset, load);
  const std::uint64_t budget = 1 + 4 * generations;  // the evaluations of `generations` generations
  std::printf("workload: %s, 10 images at 320x240, graph length 50, MCC, seed %llu, %llu generations\n\n",
              dataset.c_str(), static_cast<unsigned long long>(seed), static_cast<unsigned long long>(generations));

  NeverSync never;
  const Run a = run(d.train, never, seed, generations, false);
  JobCoordinator local(d.train, {}, FitnessType::mcc, StopCriteria{-1.0, budget, 0});
  const Run b = run(d.train, local, seed, generations, true);

  const DdsRun plain =
      run_over_dds(d.train, budget, seed, generations, static_cast<dds_domainid_t>(domain), std::nullopt);
  const Run& c = plain.run;
  std::optional<DdsRun> secured;
  if (!security.empty())
    secured = run_over_dds(d.train, budget, seed, generations, static_cast<dds_domainid_t>(domain + 1),
                           std::filesystem::path(security));

  auto line = [&](const char* label, const Run& r) {
    std::printf("%-34s %6llu evals %7.2f s %8.1f evals/s  best %.4f\n", label,
                static_cast<unsigned long long>(r.report.evaluations), r.seconds, r.report.evaluations / r.seconds,
                r.report.fitness);
  };
  line("never syncs", a);
  line("syncs every 10 generations, local", b);
  line("syncs every 10 generations, DDS", c);
  if (secured) line("syncs every 10 generations, DDS Sec.", secured->run);
  const bool same = a.report.fitness == b.report.fitness && b.report.fitness == c.report.fitness &&
                    (!secured || secured->run.report.fitness == c.report.fitness);
  std::printf("  same lineage: %s\n", same ? "yes" : "NO");
  std::printf("  local sync throughput / never: %.3f   (%llu syncs)\n",
              (b.report.evaluations / b.seconds) / (a.report.evaluations / a.seconds),
              static_cast<unsigned long long>(local.snapshot().syncs));
  const auto over_dds = [&](const char* label, const DdsRun& r) {
    std::printf("  %s throughput / never: %.3f   (%llu syncs served, %llu timeouts; %.2f ms a sync more than never)\n",
                label, (r.run.report.evaluations / r.run.seconds) / (a.report.evaluations / a.seconds),
                static_cast<unsigned long long>(r.served), static_cast<unsigned long long>(r.timeouts),
                r.served ? 1000.0 * (r.run.seconds - a.seconds) / static_cast<double>(r.served) : 0.0);
  };
  over_dds("DDS sync         ", plain);
  if (secured) {
    over_dds("DDS Security sync", *secured);
    std::printf("  DDS Security / DDS throughput: %.3f\n",
                (secured->run.report.evaluations / secured->run.seconds) / (c.report.evaluations / c.seconds));
    // The island's best genome, as every sync carries one; 10 blocks of 200 round trips each way.
    Rng rng(seed);
    const Genome g = random_genome(50, static_cast<int>(d.train.front().planes.size()), rng);
    const auto [plain_ms, secure_ms] =
        round_trips(g, 10, 200, static_cast<dds_domainid_t>(domain + 2), std::filesystem::path(security));
    std::printf(
        "  sync round trip, no claim (2000 each, alternating blocks): DDS %.3f ms, DDS Security %.3f ms, "
        "ratio %.2f\n",
        plain_ms, secure_ms, secure_ms / plain_ms);
  }
  return 0;
}
