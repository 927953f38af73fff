#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <set>

#include "../island/synthetic.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/server/job_store.hpp"
#include "support/demo_samples.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

// Version 0: the schema exactly as cgpip wrote it before the store kept a schema version. Copied, not
// shared with the store, so that a change to the store's migrations cannot change this fixture.
constexpr const char* kVersion0Schema = R"sql(
  CREATE TABLE IF NOT EXISTS jobs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    name TEXT NOT NULL,
    state TEXT NOT NULL DEFAULT 'queued',
    settings TEXT NOT NULL,
    dataset_kind TEXT NOT NULL,
    created TEXT NOT NULL DEFAULT (datetime('now')));
  CREATE TABLE IF NOT EXISTS shards (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    idx INTEGER NOT NULL,
    role TEXT NOT NULL CHECK (role IN ('train', 'validation')),
    name TEXT NOT NULL,
    image_png BLOB NOT NULL,
    target_png BLOB NOT NULL,
    PRIMARY KEY (job_id, idx));
  CREATE TABLE IF NOT EXISTS bests (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    seq INTEGER NOT NULL,
    genome TEXT NOT NULL,
    fitness REAL NOT NULL,
    evaluations INTEGER NOT NULL,
    seconds REAL NOT NULL,
    recorded TEXT NOT NULL DEFAULT (datetime('now')),
    PRIMARY KEY (job_id, seq));
  CREATE TABLE IF NOT EXISTS progress (
    job_id INTEGER PRIMARY KEY REFERENCES jobs(id),
    evaluations INTEGER NOT NULL,
    seconds REAL NOT NULL,
    rejected_claims INTEGER NOT NULL,
    stop_reason TEXT NOT NULL,
    training_score REAL NOT NULL,
    validation_score REAL NOT NULL);
  CREATE TABLE IF NOT EXISTS syncs (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    seq INTEGER NOT NULL,
    seconds REAL NOT NULL,
    evaluations INTEGER NOT NULL,
    island TEXT NOT NULL,
    claimed_fitness REAL NOT NULL,
    best_fitness REAL NOT NULL,
    validation REAL NOT NULL,
    improved INTEGER NOT NULL,
    PRIMARY KEY (job_id, seq));
)sql";

// The file through SQLite itself, as the sqlite3 shell would see it.
class Raw {
 public:
  explicit Raw(const std::filesystem::path& file) { REQUIRE(sqlite3_open(file.string().c_str(), &db_) == SQLITE_OK); }
  ~Raw() { sqlite3_close(db_); }
  void exec(const std::string& sql) {
    char* error = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
    INFO(sql << ": " << (error ? error : ""));
    sqlite3_free(error);
    REQUIRE(rc == SQLITE_OK);
  }
  std::int64_t integer(const std::string& sql) {
    sqlite3_stmt* q = nullptr;
    REQUIRE(sqlite3_prepare_v2(db_, sql.c_str(), -1, &q, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(q) == SQLITE_ROW);
    const std::int64_t v = sqlite3_column_int64(q, 0);
    sqlite3_finalize(q);
    return v;
  }

 private:
  sqlite3* db_ = nullptr;
};

// A database as cgpip made it before: in WAL mode, with one job that has made progress and has a best.
void write_version0(const std::filesystem::path& file, const Genome& best) {
  Raw db(file);
  db.exec("PRAGMA journal_mode=WAL; PRAGMA foreign_keys=ON; PRAGMA synchronous=NORMAL;");
  db.exec(kVersion0Schema);
  db.exec(
      "INSERT INTO jobs (name, state, settings, dataset_kind) VALUES ('old cup', 'running', "
      "'{\"max_evaluations\":5000}', 'mask')");
  db.exec("INSERT INTO progress VALUES (1, 1200, 3.5, 2, '', 0.75, 0.5)");
  db.exec("INSERT INTO bests (job_id, seq, genome, fitness, evaluations, seconds) VALUES (1, 0, '" +
          genome_to_json(best).dump() + "', 0.25, 800, 2.0)");
  CHECK(db.integer("PRAGMA user_version") == 0);
}

}  // namespace

TEST_CASE("a database from before schema versions opens with its jobs and is migrated to the current version") {
  TempDir tmp("store_v0");
  const auto file = tmp.path() / "jobs.db";
  Rng rng(9);
  const Genome best = random_genome(20, 7, rng);
  write_version0(file, best);
  {
    JobStore store(file);
    const auto job = store.job(1);
    REQUIRE(job);
    CHECK(job->name == "old cup");
    CHECK(job->state == JobState::running);
    CHECK(job->settings["max_evaluations"] == 5000);
    CHECK(store.dataset_kind(1) == TargetKind::mask);
    const JobProgress p = store.progress(1);
    CHECK(p.evaluations == 1200);
    CHECK(p.rejected_claims == 2);
    CHECK(p.training_score == 0.75);
    REQUIRE(store.best(1));
    CHECK(store.best(1)->genome == best);
    CHECK(store.best(1)->evaluations == 800);
    // And it goes on as any database: a new job after the old one.
    Dataset d;
    d.name = "new";
    d.train = demo_samples(0, 1, {64, 48});
    CHECK(store.create_job("new", nlohmann::json::object(), d) == 2);
  }
  Raw db(file);
  CHECK(JobStore::kSchemaVersion >= 1);
  CHECK(db.integer("PRAGMA user_version") == JobStore::kSchemaVersion);
  CHECK(db.integer("SELECT COUNT(*) FROM jobs") == 2);
  // Migrated, it has an identity, and keeps it: opening a current database again changes nothing.
  std::uint64_t epoch = 0;
  {
    JobStore again(file);
    epoch = again.epoch();
  }
  CHECK(epoch != 0);
  CHECK(db.integer("SELECT COUNT(*) FROM identity") == 1);
  {
    JobStore again(file);
    CHECK(again.epoch() == epoch);
  }
  CHECK(db.integer("PRAGMA user_version") == JobStore::kSchemaVersion);
  CHECK(db.integer("SELECT COUNT(*) FROM jobs") == 2);
}

TEST_CASE("each database has its own epoch, so that equal job ids of two databases are told apart") {
  TempDir tmp("store_epoch");
  std::set<std::uint64_t> epochs;
  for (int i = 0; i < 8; ++i) {
    JobStore store(tmp.path() / ("db" + std::to_string(i) + ".db"));
    CHECK(store.epoch() != 0);
    CHECK(store.epoch() < (std::uint64_t{1} << 63));  // stored as a positive SQLite integer
    epochs.insert(store.epoch());
  }
  CHECK(epochs.size() == 8);
}

TEST_CASE("an empty file and a new file get the current schema") {
  TempDir tmp("store_new");
  const auto empty = tmp.path() / "empty.db";
  write_file(empty, "");
  REQUIRE(std::filesystem::file_size(empty) == 0);
  for (const auto& file : {empty, tmp.path() / "new.db"}) {
    {
      JobStore store(file);
      CHECK(store.jobs().empty());
      Dataset d;
      d.name = "j";
      d.train = demo_samples(0, 1, {64, 48});
      CHECK(store.create_job("j", nlohmann::json::object(), d) == 1);
    }
    Raw db(file);
    CHECK(db.integer("PRAGMA user_version") == JobStore::kSchemaVersion);
    CHECK(db.integer("SELECT COUNT(*) FROM shards") == 1);
  }
}

TEST_CASE("a database of a newer schema is refused with both versions named, and left untouched") {
  TempDir tmp("store_v99");
  const auto file = tmp.path() / "future.db";
  Rng rng(9);
  write_version0(file, random_genome(20, 7, rng));
  // Out of WAL mode too, so that switching it on (a write to the header) would show.
  { Raw(file).exec("PRAGMA journal_mode=DELETE; PRAGMA user_version = 99"); }
  REQUIRE_FALSE(std::filesystem::exists(file.string() + "-wal"));  // all of it is in the file now
  const std::string before = read_file(file);
  REQUIRE(!before.empty());
  CHECK_THROWS_MATCHES(JobStore(file), StoreError,
                       Catch::Message(file.string() +
                                      ": the database has schema version 99, this cgpip supports "
                                      "versions up to " +
                                      std::to_string(JobStore::kSchemaVersion) +
                                      "; it was left untouched (open it with the cgpip that made it, or a newer one)"));
  CHECK(read_file(file) == before);
  CHECK(Raw(file).integer("PRAGMA user_version") == 99);
  CHECK(Raw(file).integer("SELECT COUNT(*) FROM jobs") == 1);
}
