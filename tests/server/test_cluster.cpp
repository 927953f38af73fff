#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <thread>

#include <sqlite3.h>

#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/program_cost.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/island_pool.hpp"
#include "cgpip/server/cluster.hpp"
#include "cgpip/server/job_result.hpp"
#include "support/demo_samples.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

namespace {

Dataset small_dataset(std::size_t first = 0) { return test::demo_dataset(first); }

JobSettings small_job(std::uint64_t budget) {
  JobSettings s;
  s.graph_length = 20;
  s.stop.max_evaluations = budget;
  return s;
}

std::map<std::int64_t, int> islands_per_job(const Cluster& c) {
  std::map<std::int64_t, int> n;
  for (const auto& [island, job] : c.assignments()) ++n[job];
  return n;
}

// Runs `islands` islands on the cluster until `done` says so, ticking the cluster as a server does.
template <typename Done>
IslandPoolReport run_islands(Cluster& cluster, int islands, Done done) {
  IslandPoolSettings pool;
  pool.islands = islands;
  pool.evaluator.cache_bytes = std::size_t{16} << 20;
  std::atomic<bool> stop{false};
  IslandPoolReport report;
  std::thread runner([&] { report = run_island_pool(cluster, pool, stop); });
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!done() && std::chrono::steady_clock::now() < end) {
    cluster.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stop = true;
  runner.join();
  return report;
}

}  // namespace

TEST_CASE("islands are split fairly over the running jobs, and a cancelled job frees its islands at once") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  for (int k = 0; k < 5; ++k) cluster.report({"i" + std::to_string(k), 0, 0, 1.0});
  CHECK(islands_per_job(cluster) == std::map<std::int64_t, int>{{0, 5}});

  const std::int64_t a = cluster.submit("a", small_job(0), small_dataset());
  CHECK(islands_per_job(cluster) == std::map<std::int64_t, int>{{a, 5}});
  const std::int64_t b = cluster.submit("b", small_job(0), small_dataset());
  const auto split = islands_per_job(cluster);
  CHECK(split.at(a) + split.at(b) == 5);
  CHECK(std::abs(split.at(a) - split.at(b)) <= 1);
  // A brief reaches exactly the islands of its job.
  for (const auto& [island, job] : cluster.assignments()) {
    const auto brief = cluster.assigned(island);
    REQUIRE(brief);
    CHECK(brief->id == job);
    CHECK(brief->training->size() == 3);
    CHECK(cluster.still_assigned(island, job));
  }

  // Islands that stay on their job are not moved when another joins.
  const auto before = cluster.assignments();
  cluster.report({"i5", 0, 0, 1.0});
  const auto after = cluster.assignments();
  for (const auto& [island, job] : before) CHECK(after.at(island) == job);
  CHECK(islands_per_job(cluster).at(a) == 3);
  CHECK(islands_per_job(cluster).at(b) == 3);

  cluster.cancel(a);
  CHECK(islands_per_job(cluster) == std::map<std::int64_t, int>{{b, 6}});
  CHECK(store.job(a)->state == JobState::cancelled);
  CHECK_THROWS_WITH(cluster.cancel(a), Catch::Contains("not running (cancelled)"));
  CHECK_THROWS_WITH(cluster.cancel(99), Catch::Contains("no job 99"));
  // An island still holding the cancelled job's coordinator is told to stop.
  Rng rng(1);
  CHECK(cluster.coordinator(a).sync({"i0", random_genome(20, 7, rng), 0.5, 10}).stop);

  cluster.island_lost("i0");
  CHECK(cluster.assignments().count("i0") == 0);
  cluster.cancel(b);
  CHECK(islands_per_job(cluster) == std::map<std::int64_t, int>{{0, 5}});
}

TEST_CASE("the cluster shares islands by their reported speed: one fast island balances three slow ones") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  // A fast machine's island, and three of a machine a third as fast.
  cluster.report({"fast", 0, 0, 1.0, 3.0});
  for (int k = 0; k < 3; ++k) cluster.report({std::string("slow").append(std::to_string(k)), 0, 0, 1.0, 1.0});
  const std::int64_t a = cluster.submit("a", small_job(0), small_dataset());
  const std::int64_t b = cluster.submit("b", small_job(0), small_dataset());
  // By count it would be 2 and 2; by speed the fast island alone is worth the three slow ones.
  const auto jobs = cluster.assignments();
  const std::int64_t fast_job = jobs.at("fast");
  CHECK((fast_job == a || fast_job == b));
  CHECK(islands_per_job(cluster).at(fast_job) == 1);
  CHECK(islands_per_job(cluster).at(fast_job == a ? b : a) == 3);
  for (const Cluster::IslandView& v : cluster.islands()) CHECK(v.speed == (v.id == "fast" ? 3.0 : 1.0));

  // A speed no island can have is not stored: the island keeps what it reported before.
  cluster.report({"fast", fast_job, 0, 1.0, std::nan("")});
  cluster.report({"slow0", jobs.at("slow0"), 0, 1.0, -2.0});
  for (const Cluster::IslandView& v : cluster.islands()) CHECK(v.speed == (v.id == "fast" ? 3.0 : 1.0));
}

TEST_CASE("an island silent for longer than the timeout is taken for dead and its job goes on") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  ClusterOptions options;
  options.island_timeout_seconds = 0.3;
  Cluster cluster(store, options);
  const std::int64_t job = cluster.submit("a", small_job(0), small_dataset());
  cluster.report({"quiet", 0, 0, 1.0});
  cluster.report({"talker", 0, 0, 1.0});
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(800);
  while (std::chrono::steady_clock::now() < end) {
    cluster.report({"talker", job, 0, 1.0});
    cluster.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto a = cluster.assignments();
  CHECK(a.count("quiet") == 0);
  CHECK(a.at("talker") == job);
  CHECK(cluster.status(job).at(0).state == JobState::running);
}

TEST_CASE("two jobs run side by side to their budgets; a restarted cluster resumes from the stored state") {
  test::TempDir dir("cluster");
  const auto db = dir.path() / "jobs.db";
  std::int64_t a = 0, b = 0;
  double stored_a = 0;
  {
    JobStore store(db);
    Cluster cluster(store);
    a = cluster.submit("a", small_job(600), small_dataset(0));
    b = cluster.submit("b", small_job(1000000), small_dataset(5));
    run_islands(cluster, 3, [&] { return !cluster.is_running(a); });
    CHECK(store.job(a)->state == JobState::done);
    CHECK(store.job(b)->state == JobState::running);
    const JobProgress p = store.progress(a);
    CHECK(p.evaluations >= 600);
    CHECK(p.stop_reason == "evaluation budget spent");
    const auto history = store.best_history(a);
    REQUIRE(!history.empty());
    for (std::size_t i = 1; i < history.size(); ++i) CHECK(history[i].fitness < history[i - 1].fitness);
    stored_a = history.back().fitness;
    CHECK(store.sync_history(a).size() == cluster.snapshot(a)->syncs);
    CHECK(cluster.snapshot(a)->training.fitness == Approx(stored_a).margin(1e-12));
  }
  // The cluster was "killed" with job b running: a new one on the same file continues b.
  JobStore store(db);
  const JobProgress before = store.progress(b);
  const auto best_before = store.best(b);
  REQUIRE(best_before);
  Cluster cluster(store);
  CHECK(cluster.running_jobs().size() == 1);
  const auto resumed = cluster.snapshot(b);
  REQUIRE(resumed);
  CHECK(resumed->has_best);
  CHECK(resumed->training.fitness == Approx(best_before->fitness).margin(1e-12));
  CHECK(resumed->evaluations == before.evaluations);
  cluster.cancel(b);
  CHECK(store.best(b)->fitness <= best_before->fitness);
  CHECK(store.best(a)->fitness == stored_a);
}

// Changes the store's file behind its back, as a disk fault or another build would.
void corrupt(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* raw = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &raw) == SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, &error);
  INFO((error ? error : ""));
  sqlite3_free(error);
  sqlite3_close(raw);
  REQUIRE(rc == SQLITE_OK);
}

TEST_CASE("a stored job that no longer loads is failed with the reason, and the server starts with the others") {
  test::TempDir dir("cluster_corrupt");
  const auto db = dir.path() / "jobs.db";
  std::int64_t good = 0, broken_shard = 0, broken_best = 0, other_planes = 0;
  {
    JobStore store(db);
    Cluster cluster(store);
    good = cluster.submit("good", small_job(1000000), small_dataset(0));
    broken_shard = cluster.submit("shard", small_job(1000000), small_dataset(5));
    broken_best = cluster.submit("best", small_job(1000000), small_dataset(5));
    other_planes = cluster.submit("planes", small_job(1000000), small_dataset(5));
    Rng rng(4);
    store.record_best(broken_best, {random_genome(20, 7, rng), 0.5, 10, 1.0});
    store.record_best(other_planes, {random_genome(20, 3, rng), 0.5, 10, 1.0});  // a genome of 3 planes
  }
  corrupt(db,
          "UPDATE shards SET image_png = x'00112233' WHERE job_id = " + std::to_string(broken_shard) + " AND idx = 1");
  corrupt(db, "UPDATE bests SET genome = '{\"format\": \"cgpip-genome\", \"version\": 9}' WHERE job_id = " +
                  std::to_string(broken_best));
  JobStore store(db);
  std::vector<std::string> lines;
  Cluster cluster(store, ClusterOptions{5.0, [&](const std::string& line) { lines.push_back(line); }});
  // Before, the first of these threw out of the constructor and no job ran at all.
  CHECK(cluster.is_running(good));
  for (const std::int64_t id : {broken_shard, broken_best, other_planes}) {
    INFO("job " << id);
    CHECK_FALSE(cluster.is_running(id));
    CHECK(store.job(id)->state == JobState::failed);
    CHECK(store.progress(id).stop_reason.starts_with("cannot resume: "));
    CHECK(store.job(id)->shards == 5);  // the rows stay for whoever looks into them
  }
  CHECK(store.progress(broken_best).stop_reason.find("version") != std::string::npos);
  CHECK(store.progress(other_planes).stop_reason.find("reads 3 input planes, the job's images have 7") !=
        std::string::npos);
  std::size_t said = 0;
  for (const std::string& line : lines) said += line.find("cannot resume") != std::string::npos;
  CHECK(said == 3);
  // A failed job is not resumed again by the next server.
  Cluster again(store);
  CHECK(again.running_jobs().size() == 1);
}

TEST_CASE("a job seeded from another starts from that job's best, scored on its own images") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  const std::int64_t first = cluster.submit("first", small_job(400), small_dataset(0));
  run_islands(cluster, 2, [&] { return !cluster.is_running(first); });
  const auto seed = store.best(first);
  REQUIRE(seed);
  const std::int64_t second = cluster.submit("second", small_job(0), small_dataset(7), first);
  const auto s = cluster.snapshot(second);
  REQUIRE(s->has_best);
  CHECK(s->best.nodes.size() == seed->genome.nodes.size());
  CHECK(store.best(second)->fitness == Approx(s->training.fitness));
  CHECK(store.best(second)->evaluations == 0);
  CHECK_THROWS_WITH(cluster.submit("x", small_job(0), small_dataset(), 77), Catch::Contains("job 77 has no best"));
  cluster.cancel(second);
}

TEST_CASE("a dataset that does not fit its job is refused before anything is stored") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  Dataset empty;
  CHECK_THROWS_WITH(cluster.submit("e", small_job(0), empty), Catch::Contains("no training images"));
  JobSettings mae = small_job(0);
  mae.fitness = FitnessType::mae;
  CHECK_THROWS_WITH(cluster.submit("m", mae, small_dataset()), Catch::Contains("mcc needs masks"));
  Dataset odd = small_dataset();
  odd.train[1].target = cv::Mat::zeros(10, 10, CV_8UC1);
  CHECK_THROWS_WITH(cluster.submit("o", small_job(0), odd), Catch::Contains(odd.train[1].name));
  CHECK(store.jobs().empty());
}

TEST_CASE("job settings survive JSON, and bad settings name their field") {
  JobSettings s;
  s.fitness = FitnessType::mae;
  s.graph_length = 33;
  s.seed = 1234567890123ULL;
  s.sync_interval = 7;
  s.stop = {0.25, 999, 12.5};
  const JobSettings back = job_settings_from_json(to_json(s));
  CHECK(back.fitness == s.fitness);
  CHECK(back.graph_length == 33);
  CHECK(back.seed == s.seed);
  CHECK(back.sync_interval == 7);
  CHECK(back.stop.target_fitness == 0.25);
  CHECK(back.stop.max_evaluations == 999);
  CHECK(back.stop.time_limit_seconds == 12.5);
  CHECK(job_settings_from_json(nlohmann::json::object()).graph_length == kDefaultGraphLength);
  CHECK_THROWS_WITH(job_settings_from_json({{"graph_length", 0}}), Catch::Contains("graph_length"));
  CHECK_THROWS_WITH(job_settings_from_json({{"graph_length", "50"}}),
                    Catch::Contains("graph_length: expected an integer"));
  CHECK_THROWS_WITH(job_settings_from_json({{"fitness", "rmse"}}), Catch::Contains("fitness"));
  CHECK_THROWS_WITH(job_settings_from_json({{"sync_interval", -3}}), Catch::Contains("sync_interval"));
  CHECK_THROWS_WITH(job_settings_from_json({{"target_fitness", -1.0}}), Catch::Contains("target_fitness"));
  CHECK_THROWS_WITH(job_settings_from_json(nlohmann::json::array()), Catch::Contains("object"));
}

TEST_CASE("a job's search settings survive JSON; a stored job without them resumes with the thesis' search") {
  JobSettings s;
  s.search = SearchSettings::all_levers();
  s.search.augment = 3;
  s.search.restart_after = 12345;
  s.search.parsimony_price = 0.0025;
  s.search.mirror = 2;
  CHECK(job_settings_from_json(to_json(s)).search == s.search);
  CHECK(job_settings_from_json(nlohmann::json::object()).search == SearchSettings::thesis());
  CHECK_THROWS_WITH(job_settings_from_json({{"endpoints", "otsu,median"}}), Catch::Contains("endpoints"));
  CHECK_THROWS_WITH(job_settings_from_json({{"endpoints", std::string(100000, 'o')}}), Catch::Contains("endpoints"));
  CHECK_THROWS_WITH(job_settings_from_json({{"parsimony", 1}}), Catch::Contains("parsimony"));
  CHECK_THROWS_WITH(job_settings_from_json({{"augment", 5}}), Catch::Contains("augment"));
  CHECK_THROWS_WITH(job_settings_from_json({{"mirror", 4}}), Catch::Contains("mirror"));
  CHECK_THROWS_WITH(job_settings_from_json({{"mirror", "yes"}}), Catch::Contains("mirror"));
  CHECK_THROWS_WITH(job_settings_from_json({{"parsimony_price", 0.5}}), Catch::Contains("parsimony_price"));
  CHECK_THROWS_WITH(job_settings_from_json({{"parsimony_price", -0.001}}), Catch::Contains("parsimony_price"));
  CHECK_THROWS_WITH(job_settings_from_json({{"selection_share", 0.9}}), Catch::Contains("selection_share"));
  CHECK_THROWS_WITH(job_settings_from_json({{"fitness_aggregate", "mean"}}), Catch::Contains("fitness_aggregate"));
  CHECK_THROWS_WITH(job_settings_from_json({{"restart_after", -1}}), Catch::Contains("restart_after"));
  CHECK_THROWS_WITH(job_settings_from_json({{"restart_after", 2000000000}}), Catch::Contains("restart_after"));
  CHECK(SearchSettings::all_levers().aggregate == MccAggregate::per_image);
}

TEST_CASE("a per-image job's islands and server agree on its fitness: no claim rejected, the best is per image") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  JobSettings per_image = small_job(800);
  per_image.search.aggregate = MccAggregate::per_image;
  const Dataset data = small_dataset();
  const std::int64_t id = cluster.submit("p", per_image, data);
  run_islands(cluster, 2, [&] { return !cluster.is_running(id); });
  REQUIRE(store.job(id)->state == JobState::done);
  CHECK(store.progress(id).rejected_claims == 0);
  const auto best = store.best(id);
  REQUIRE(best);
  // The stored fitness is the per-image one, computed here from each image's counts.
  const Phenotype p = decode(best->genome);
  double mean = 0;
  for (const Sample& s : data.train)
    mean += confusion(run_program(p, s.planes), s.target, p.threshold).mcc() / static_cast<double>(data.train.size());
  CHECK(best->fitness == Approx(1.0 - std::abs(mean)).margin(1e-9));
}

TEST_CASE("the status of a job says its state, counters, best and islands as the store and cluster know them") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  const std::int64_t a = cluster.submit("a", small_job(0), small_dataset());
  for (const char* island : {"x-1", "x-0"}) cluster.report({island, 0, 0, 1.0});
  const std::int64_t b = cluster.submit("b", small_job(0), small_dataset(7));

  const std::vector<JobStatus> all = cluster.status();
  REQUIRE(all.size() == 2);
  CHECK(all[0].id == a);
  CHECK(all[1].id == b);
  const JobStatus s = cluster.status(a).at(0);
  CHECK(s.id == a);
  CHECK(s.name == "a");
  CHECK(s.state == JobState::running);
  CHECK(s.settings == to_json(small_job(0)));
  CHECK(s.shards == 5);
  CHECK(s.evaluations == 0);
  CHECK_FALSE(s.best_fitness);
  CHECK(s.rejected_claims == 0);
  // One island each; the ids are those the islands reported.
  REQUIRE(s.islands.size() == 1);
  REQUIRE(all[1].islands.size() == 1);
  CHECK(std::set<std::string>{s.islands[0], all[1].islands[0]} == std::set<std::string>{"x-0", "x-1"});

  // A false claim is counted; an honest one becomes the best, with its fitness in the status.
  Rng rng(3);
  Coordinator& sync = cluster.coordinator(s.islands[0], a);
  sync.sync({s.islands[0], random_genome(20, 7, rng), 0.0, 40});
  sync.sync({s.islands[0], random_genome(20, 7, rng), 10.0, 80});  // no fitness is above 10
  const JobStatus after = cluster.status(a).at(0);
  CHECK(after.rejected_claims == 1);
  CHECK(after.evaluations == 120);
  REQUIRE(after.best_fitness);
  CHECK(*after.best_fitness == store.best(a)->fitness);
  CHECK(*after.best_fitness == cluster.snapshot(a)->training.fitness);

  cluster.cancel(a);
  const JobStatus over = cluster.status(a).at(0);
  CHECK(over.state == JobState::cancelled);
  CHECK(over.stop_reason == "cancelled");
  CHECK(over.islands.empty());
  CHECK(cluster.status(b).at(0).islands.size() == 2);
  CHECK_THROWS_WITH(cluster.status(99), Catch::Contains("no job 99"));
}

TEST_CASE("a cluster job with the time objective keeps a front of its accepted bests, each verified by the server") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  JobSettings timed = small_job(3000);
  timed.search.time_objective = true;
  timed.seed = 4;  // a seed whose front holds more than the best: other seeds' last best is also the fastest
  // One island, one job at a time: the run is the same every time.
  const std::int64_t id = cluster.submit("t", timed, small_dataset());
  run_islands(cluster, 1, [&] { return !cluster.is_running(id); });
  REQUIRE(store.job(id)->state == JobState::done);
  const std::int64_t plain = cluster.submit("p", small_job(400), small_dataset(3));
  run_islands(cluster, 1, [&] { return !cluster.is_running(plain); });
  REQUIRE_FALSE(store.best_history(plain).empty());

  const std::vector<StoredBest> bests = store.best_history(id);
  const JobResult result = load_job_result(store, id, false);
  // More than the best alone: an earlier, less fit best was faster.
  REQUIRE(result.front.size() >= 2);
  REQUIRE(result.front.size() < bests.size());
  // Every point is an accepted best, and none beats another in both fitness and estimated time; every best left
  // out is beaten (or equalled) by a point, unless the front was full and dropped it for crowding.
  auto ms = [](const StoredBest& b) { return estimated_program_ms(decode(b.genome)); };
  auto is_best = [&](const StoredBest& p) {
    return std::any_of(bests.begin(), bests.end(),
                       [&](const StoredBest& b) { return b.genome == p.genome && b.fitness == p.fitness; });
  };
  for (std::size_t i = 0; i < result.front.size(); ++i) {
    CHECK(is_best(result.front[i]));
    if (i > 0) {  // fastest first, so the fitness falls along it
      CHECK(ms(result.front[i]) >= ms(result.front[i - 1]));
      CHECK(result.front[i].fitness < result.front[i - 1].fitness);
    }
  }
  for (const StoredBest& b : bests)
    CHECK((result.front.size() == ParetoFront::kDefaultCapacity ||
           std::any_of(result.front.begin(), result.front.end(),
                       [&](const StoredBest& p) { return p.fitness <= b.fitness && ms(p) <= ms(b); })));
  // The job's best is the fittest accepted best, so it ends the front.
  CHECK(result.front.back().genome == store.best(id)->genome);
  // A job without the objective has none.
  CHECK(load_job_result(store, plain, false).front.empty());
}

TEST_CASE("an AP50 job whose images have no instance labels is refused, naming the cause") {
  test::TempDir dir("cluster");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  JobSettings s = small_job(100);
  s.search.aggregate = MccAggregate::ap50;
  CHECK_THROWS_WITH(cluster.submit("a", s, small_dataset()),
                    Catch::Contains("ap50 fitness needs instance labels") && Catch::Contains("cgpip train"));
  CHECK(store.jobs().empty());  // nothing stored
  CHECK(job_settings_from_json(to_json(s)).search.aggregate == MccAggregate::ap50);
}

TEST_CASE("a cluster that does not store images runs a job as one that does, and refuses to give images back") {
  const auto run = [](bool store_images, std::vector<EncodedShard>* shards) {
    JobStore store(":memory:");
    ClusterOptions options;
    options.store_images = store_images;
    Cluster cluster(store, options);
    const std::int64_t id = cluster.submit("j", small_job(400), small_dataset(0));
    run_islands(cluster, 1, [&] { return !cluster.is_running(id); });
    if (store_images) {
      *shards = cluster.shards(id);
      CHECK(cluster.result(id, true).dataset.train.size() == small_dataset(0).train.size());
    } else {
      CHECK(store.shards(id).empty());
      CHECK_THROWS_WITH(cluster.shards(id), Catch::Contains("images are not stored"));
      CHECK_THROWS_WITH(cluster.result(id, true), Catch::Contains("images are not stored"));
    }
    // Without images the rest of the result is all there.
    const JobResult r = cluster.result(id, false);
    REQUIRE(r.best);
    return std::make_pair(r.best->genome, r.history.size());
  };
  std::vector<EncodedShard> shards;
  const auto with = run(true, &shards);
  const auto without = run(false, nullptr);
  const Dataset d = small_dataset(0);
  CHECK(shards.size() == d.train.size() + d.validation.size());
  // One island on one seed: the same lineage whether or not the images went to the store.
  CHECK(with.first == without.first);
  CHECK(with.second == without.second);
}
