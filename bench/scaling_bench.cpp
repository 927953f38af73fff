// How the cost of evaluation grows with the work: evaluations per second against the number of
// training images (5, 10, 20, 40), their size (160x120 to 1280x960) and the graph length (25, 50, 100, 200), with
// each island's peak memory beside them. Each point runs in a forked child that loads its own images.
//
// Two figures per point:
//   - fixed programs: the same programs evaluated on every workload (a walk of the mutation operator from one
//     random genome, each program run in full, no rejection, no program memo), so that only the work changes.
//     Per graph length the walk is over genomes of that length, which changes the programs: their mean size is
//     shown;
//   - island: a real 1+4 island from one seed, as bench_evaluator runs it. Its lineage depends on the images, so
//     its rate also moves with the functions the run happens to use.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/mutation.hpp"
#include "cgpip/island/island.hpp"
#include "island_runs.hpp"

using namespace cgpip;

namespace {

struct Point {
  double cpu_seconds = 0, peak_rss_mib = 0;  // set by in_child
  double loaded_rss_mib = 0;                 // after loading the images, before evaluating
  double fixed_seconds = 0, island_seconds = 0;
  std::uint64_t fixed_programs = 0, fixed_ops = 0, island_evaluations = 0;
  double island_fitness = 1;
};

double rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Non-empty programs along a walk of the mutation operator, each other than the one before it (the walk may come
// back to a program it made earlier).
std::vector<Phenotype> walk(int graph_length, int planes, std::uint64_t seed, std::size_t count) {
  Rng rng(seed);
  Genome g = random_genome(graph_length, planes, rng);
  std::vector<Phenotype> programs;
  for (int step = 0; programs.size() < count && step < 100000; ++step) {
    g = mutate(g, rng);
    Phenotype p = decode(g);
    if (p.ops.empty() || (!programs.empty() && p == programs.back())) continue;
    programs.push_back(std::move(p));
  }
  return programs;
}

Point run_point(const std::string& folder, std::size_t images, cv::Size size, int graph_length, std::uint64_t seed,
                std::size_t programs, std::uint64_t evaluations) {
  cv::setNumThreads(1);
  LoadOptions load;
  load.resize = size;
  load.train_count = images;
  const Dataset d = load_dataset(folder, load);
  Point p;
  p.loaded_rss_mib = rss_mib();
  const std::vector<Phenotype> fixed = walk(graph_length, static_cast<int>(d.plane_count()), seed, programs);
  // The walk may come back to a program it made before; without the program memo each is run again, so these
  // rows measure what running a program costs. The island below keeps the defaults.
  const EvaluatorOptions fixed_options{.memo_entries = 0};
  {
    // Once untimed first: the child's heap is fresh, and this VM's page faults on new memory (the node cache
    // filling, the images of the first calls) cost a fixed time per point that would make larger points look
    // cheaper per pixel. Freed image memory is kept (image_memory.hpp), so the timed pass below faults little.
    Evaluator warm(d.train, FitnessType::mcc, fixed_options);
    for (const Phenotype& program : fixed) warm.evaluate(program);
  }
  {
    Evaluator evaluator(d.train, FitnessType::mcc, fixed_options);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Phenotype& program : fixed) evaluator.evaluate(program);
    p.fixed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.fixed_programs = fixed.size();
    p.fixed_ops = evaluator.stats().active_operations;
  }
  {
    bench::BudgetCoordinator coordinator(evaluations);
    Evaluator evaluator(d.train, FitnessType::mcc);
    IslandSettings settings;
    settings.graph_length = graph_length;
    Island island("island", evaluator, coordinator, Rng::derive(seed, 0), settings);
    const auto t0 = std::chrono::steady_clock::now();
    const IslandReport r = island.run();
    p.island_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.island_evaluations = r.evaluations;
    p.island_fitness = r.fitness;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"How evaluation cost grows with the number of images, their size and the graph length"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/weizmann_horse";
  std::uint64_t evaluations = 1500, seed = 2;
  std::size_t programs = 300;
  app.add_option("--dataset", dataset, "Dataset folder")->capture_default_str();
  app.add_option("--programs", programs, "Fixed programs per point")->capture_default_str();
  app.add_option("--evals", evaluations, "Evaluations of the island per point")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the walk and of the island")->capture_default_str();
  int repeats = 3;
  app.add_option("--repeats", repeats, "Rounds over all points, the fastest time of each point kept")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);

  struct Row {
    std::string axis;
    std::size_t images;
    cv::Size size;
    int graph_length;
  };
  std::vector<Row> rows;
  for (std::size_t n : {5, 10, 20, 40}) rows.push_back({"images", n, {320, 240}, kDefaultGraphLength});
  for (cv::Size s : {cv::Size(160, 120), cv::Size(320, 240), cv::Size(640, 480), cv::Size(1280, 960)})
    rows.push_back({"size", 10, s, kDefaultGraphLength});
  for (int l : {25, 50, 100, 200}) rows.push_back({"graph length", 10, {320, 240}, l});

  std::printf("workload: %s, MCC, seed %llu; %zu fixed programs and an island of %llu evaluations per point\n",
              dataset.c_str(), static_cast<unsigned long long>(seed), programs,
              static_cast<unsigned long long>(evaluations));
  std::printf(
      "machine: %u hardware threads; each point in a child of its own, one thread; %d rounds, the fastest kept\n\n",
      std::thread::hardware_concurrency(), repeats);
  // Rounds over all the points rather than repeats of one point, so that a slow spell of this shared machine
  // falls on every point alike instead of on one.
  std::vector<Point> fastest(rows.size());
  for (int round = 0; round < repeats; ++round)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      const std::string name = r.axis + " " + std::to_string(r.images) + " " + std::to_string(r.size.width);
      const Point p = bench::in_child<Point>(true, name, [&] {
        return run_point(dataset, r.images, r.size, r.graph_length, seed, programs, evaluations);
      });
      Point& f = fastest[i];
      if (round == 0) {
        f = p;
        continue;
      }
      f.fixed_seconds = std::min(f.fixed_seconds, p.fixed_seconds);
      f.island_seconds = std::min(f.island_seconds, p.island_seconds);
      f.peak_rss_mib = std::max(f.peak_rss_mib, p.peak_rss_mib);
    }
  std::printf("%-13s %6s %9s %6s | %10s %9s %12s %9s | %11s | %9s %9s\n", "axis", "images", "size", "graph",
              "programs/s", "ops/prog", "us/op/Mpix", "vs first", "island ev/s", "peak MiB", "own MiB");
  std::string axis;
  double first_cost = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const Point& p = fastest[i];
    const double pixels = static_cast<double>(r.images) * r.size.area() / 1e6;
    // Microseconds per operation and per million pixels: flat where the cost grows linearly with the work.
    const double cost = 1e6 * p.fixed_seconds / static_cast<double>(p.fixed_ops) / pixels;
    if (r.axis != axis) axis = r.axis, first_cost = cost;
    std::printf("%-13s %6zu %4dx%-4d %6d | %10.1f %9.2f %12.1f %8.2fx | %11.1f | %9.1f %9.1f\n", r.axis.c_str(),
                r.images, r.size.width, r.size.height, r.graph_length,
                static_cast<double>(p.fixed_programs) / p.fixed_seconds,
                static_cast<double>(p.fixed_ops) / static_cast<double>(p.fixed_programs), cost, cost / first_cost,
                static_cast<double>(p.island_evaluations) / p.island_seconds, p.peak_rss_mib,
                p.peak_rss_mib - p.loaded_rss_mib);
  }
  std::printf(
      "\n  us/op/Mpix: time per operation and per million training pixels of the fixed programs; 'vs first' is it\n"
      "  against the first row of its axis (1.00 = linear growth). own MiB: peak memory above the loaded images.\n");
  return 0;
}
