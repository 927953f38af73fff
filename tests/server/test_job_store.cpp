#include <catch2/catch.hpp>

#include <sqlite3.h>

#include "../island/synthetic.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/server/job_store.hpp"
#include "support/demo_samples.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// A store of one job of one demo image, then changed behind the store's back by `sql`; returns the job's id.
std::int64_t tampered_job(const std::filesystem::path& file, const char* sql) {
  std::int64_t id = 0;
  {
    JobStore store(file);
    id = store.create_job("j", nlohmann::json::object(), demo_dataset(0, 1, 0));
  }
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(file.string().c_str(), &db) == SQLITE_OK);
  REQUIRE(sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
  return id;
}

}  // namespace

TEST_CASE("a job and its shards survive closing and reopening the database, pixel for pixel") {
  TempDir tmp("store");
  const auto file = tmp.path() / "jobs.db";
  const Dataset d = demo_dataset(0, 3, 2);
  std::int64_t id = 0;
  {
    JobStore store(file);
    id = store.create_job("blue cup", {{"max_evaluations", 20000}}, d);
    CHECK(store.jobs().size() == 1);
    // WAL mode: readers such as the sqlite3 shell can look while the server writes.
    CHECK(std::filesystem::exists(file.string() + "-wal"));
  }
  JobStore store(file);
  const auto job = store.job(id);
  REQUIRE(job);
  CHECK(job->name == "blue cup");
  CHECK(job->state == JobState::queued);
  CHECK(job->settings["max_evaluations"] == 20000);
  CHECK(job->shards == 5);
  const Dataset back = store.load_dataset(id);
  REQUIRE(back.train.size() == 3);
  REQUIRE(back.validation.size() == 2);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(back.train[i].name == d.train[i].name);
    CHECK(same(back.train[i].frame, d.train[i].frame));
    CHECK(same(back.train[i].target, d.train[i].target));
    for (int k = 0; k < kColourPlanes; ++k)
      CHECK(same(back.train[i].planes[static_cast<std::size_t>(k)], d.train[i].planes[static_cast<std::size_t>(k)]));
  }
  store.set_state(id, JobState::running);
  CHECK(store.job(id)->state == JobState::running);
  CHECK_THROWS_AS(store.set_state(id + 1, JobState::running), StoreError);
  CHECK_FALSE(store.job(id + 1));
}

TEST_CASE("the pages of a multi-page image are stored as its planes and come back bit for bit") {
  TempDir tmp("store-pages");
  const auto file = tmp.path() / "jobs.db";
  Dataset d = demo_dataset(0, 2, 1);
  cv::RNG rng(9);
  for (Sample& s : d.train) {
    s.planes.clear();
    for (int p = 0; p < 4; ++p) {
      cv::Mat plane(s.frame.size(), CV_32FC1);
      rng.fill(plane, cv::RNG::UNIFORM, 0.0, 255.0);
      s.planes.push_back(plane);
    }
  }
  std::int64_t id = 0;
  {
    JobStore store(file);
    id = store.create_job("stacks", {{"max_evaluations", 100}}, d);
  }
  JobStore store(file);
  const Dataset back = store.load_dataset(id);
  REQUIRE(back.train.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    REQUIRE(back.train[i].planes.size() == 4);
    for (std::size_t p = 0; p < 4; ++p) CHECK(same(back.train[i].planes[p], d.train[i].planes[p]));
  }
  // The validation image's planes are its frame's: nothing extra is stored for it.
  const std::vector<EncodedShard> shards = store.shards(id);
  REQUIRE(shards.size() == 3);
  CHECK(shards[0].planes.size() == 4 * d.train[0].frame.total() * sizeof(float));
  CHECK(shards[2].planes.empty());
  CHECK(back.validation.at(0).planes.size() == 7);
}

TEST_CASE("the stored best only ever gets better, and every accepted best is kept") {
  TempDir tmp("store_best");
  JobStore store(tmp.path() / "jobs.db");
  const std::int64_t id = store.create_job("j", nlohmann::json::object(), demo_dataset(0, 1, 0));
  Rng rng(5);
  const Genome a = random_genome(20, 7, rng), b = random_genome(20, 7, rng), c = random_genome(20, 7, rng);
  CHECK_FALSE(store.best(id));
  CHECK(store.record_best(id, {a, 0.5, 100, 1.0}));
  CHECK_FALSE(store.record_best(id, {b, 0.6, 200, 2.0}));  // worse
  CHECK_FALSE(store.record_best(id, {b, 0.5, 200, 2.0}));  // not strictly better
  CHECK(store.record_best(id, {c, 0.25, 300, 3.0}));
  const auto best = store.best(id);
  REQUIRE(best);
  CHECK(best->genome == c);
  CHECK(best->fitness == 0.25);
  CHECK(best->evaluations == 300);
  const auto history = store.best_history(id);
  REQUIRE(history.size() == 2);
  CHECK(history[0].genome == a);
  CHECK(history[1].genome == c);
}

TEST_CASE("a file that is not a database is refused with its name") {
  TempDir tmp("store_bad");
  const auto file = tmp.path() / "not-a-db.db";
  write_file(file, "this is not an SQLite database, just some text that is long enough to be read");
  try {
    JobStore store(file);
    FAIL("a text file was accepted as a database");
  } catch (const StoreError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("not-a-db.db"));
  }
}

TEST_CASE("a job whose stored state is no job state is refused with the file, the job and the text") {
  TempDir tmp("store_state");
  const auto file = tmp.path() / "jobs.db";
  const std::int64_t id = tampered_job(file, "UPDATE jobs SET state = 'paused'");
  JobStore store(file);
  CHECK_THROWS_MATCHES(
      store.job(id), StoreError,
      Catch::Message(file.string() + ": job " + std::to_string(id) +
                     ": unknown job state 'paused' (expected queued, running, done, cancelled or failed)"));
  CHECK_THROWS_AS(store.jobs(), StoreError);
}

TEST_CASE("a stored shard changed into an image bomb is refused from its header, naming the job and the shard") {
  TempDir tmp("store_bomb");
  const auto file = tmp.path() / "jobs.db";
  // The stored PNG's IHDR made to declare over 8 million pixels a side (the second byte of its width and height 0x80).
  const std::int64_t id = tampered_job(file,
                                       "UPDATE shards SET image_png = substr(image_png, 1, 17) || x'80' || "
                                       "substr(image_png, 19, 3) || x'80' || substr(image_png, 23)");
  JobStore store(file);
  CHECK_THROWS_WITH(store.load_dataset(id),
                    Catch::Contains(file.string() + ": job " + std::to_string(id) + ": shard") &&
                        Catch::Contains("is corrupt: its PNG header declares"));
}
