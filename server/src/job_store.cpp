#include "cgpip/server/job_store.hpp"

#include <chrono>
#include <iterator>

#include <sqlite3.h>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/image_input/read_image.hpp"

namespace cgpip {

namespace {

// The schema as it grew, one entry per version: entry i takes a database from version i (its
// PRAGMA user_version) to i + 1, in one transaction with the new version number. The tables of
// version 1 are those cgpip made before it counted versions, so a database of that time (version 0
// with these tables) goes through the first entry unchanged (IF NOT EXISTS) and an empty file gets
// them. A new schema is one more entry at the end; an entry once released is never edited, since
// databases out there have run it.
constexpr const char* kMigrations[] = {
    // 1: jobs, their shards, bests, progress and sync history.
    R"sql(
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
)sql",
    // 2: the database's identity (JobStore::epoch), random and never 0.
    R"sql(
  CREATE TABLE identity (epoch INTEGER NOT NULL);
  INSERT INTO identity VALUES ((random() & 0x7ffffffffffffffe) + 1);
)sql",
    // 3: input planes that are not the frame's own (a multi-page TIFF's pages); NULL: frame_to_planes.
    R"sql(
  ALTER TABLE shards ADD COLUMN planes BLOB;
)sql",
};
static_assert(std::size(kMigrations) == JobStore::kSchemaVersion);

// A prepared statement that finalises itself; errors name the database file and SQLite's message.
class Statement {
 public:
  Statement(sqlite3* db, const std::filesystem::path& file, const char* sql) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Statement& bind(int i, const std::string& v) {
    return check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Statement& bind_blob(int i, const std::vector<unsigned char>& v) {
    return check(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  // True while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(stmt_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
             : std::string();
  }
  std::vector<unsigned char> blob(int c) const {
    const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, c));
    return p ? std::vector<unsigned char>(p, p + sqlite3_column_bytes(stmt_, c)) : std::vector<unsigned char>();
  }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
    return *this;
  }
  [[noreturn]] void fail(const char* what) const {
    throw StoreError(file_.string() + ": SQLite " + what + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

void exec(sqlite3* db, const std::filesystem::path& file, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw StoreError(file.string() + ": " + text);
  }
}

// Commits at the end of the scope unless an exception is on its way, then rolls back.
// With `timing`, the time from BEGIN to the end of COMMIT is added to it, for the store's write metrics.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::filesystem::path& file, JobStore::WriteTiming* timing = nullptr)
      : db_(db), file_(file), timing_(timing), start_(std::chrono::steady_clock::now()) {
    exec(db, file, "BEGIN IMMEDIATE");
  }
  void commit() {
    exec(db_, file_, "COMMIT");
    done_ = true;
    if (timing_) {
      timing_->nanoseconds += static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start_).count());
      ++timing_->commits;
    }
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  sqlite3* db_;
  const std::filesystem::path& file_;
  JobStore::WriteTiming* timing_;
  std::chrono::steady_clock::time_point start_;
  bool done_ = false;
};

std::vector<unsigned char> png_of(const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes)) throw StoreError("cannot encode " + what + " as PNG");
  return bytes;
}

cv::Mat target8(const Sample& s, TargetKind kind) {
  if (kind == TargetKind::mask) return s.target;
  cv::Mat t;
  s.target.convertTo(t, CV_8U);  // Type A targets were read from 8-bit files
  return t;
}

int schema_version(sqlite3* db, const std::filesystem::path& file) {
  Statement q(db, file, "PRAGMA user_version");
  q.step();
  return static_cast<int>(q.integer(0));
}

// A database newer than this code is refused before anything is written to it (not even the
// journal mode), so that the cgpip that made it can still open it as it was.
void migrate(sqlite3* db, const std::filesystem::path& file) {
  auto check = [&](int version) {
    if (version < 0 || version > JobStore::kSchemaVersion)
      throw StoreError(file.string() + ": the database has schema version " + std::to_string(version) +
                       ", this cgpip supports versions up to " + std::to_string(JobStore::kSchemaVersion) +
                       "; it was left untouched (open it with the cgpip that made it, or a newer one)");
    return version;
  };
  if (check(schema_version(db, file)) == JobStore::kSchemaVersion) return;
  Transaction tx(db, file);
  // Read again under the write lock: another process may have migrated the file meanwhile.
  const int from = check(schema_version(db, file));
  for (int version = from; version < JobStore::kSchemaVersion; ++version) exec(db, file, kMigrations[version]);
  exec(db, file, ("PRAGMA user_version = " + std::to_string(JobStore::kSchemaVersion)).c_str());
  tx.commit();
}

JobRecord record_of(const Statement& q, const std::filesystem::path& file) {
  JobRecord r;
  r.id = q.integer(0);
  r.name = q.text(1);
  try {
    r.state = job_state_from_string(q.text(2));
  } catch (const JobStateError& e) {
    throw StoreError(file.string() + ": job " + std::to_string(r.id) + ": " + e.what());
  }
  try {
    r.settings = parse_bounded_json(q.text(3));
  } catch (const JsonInputError&) {
    r.settings = nlohmann::json(nlohmann::json::value_t::discarded);  // the job is then failed as it resumes
  }
  r.shards = static_cast<std::size_t>(q.integer(4));
  return r;
}

constexpr const char* kJobColumns =
    "SELECT id, name, state, settings, (SELECT COUNT(*) FROM shards WHERE job_id = jobs.id) FROM jobs";

}  // namespace

JobStore::JobStore(const std::filesystem::path& file) : file_(file) {
  if (sqlite3_open_v2(file.string().c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw StoreError(file.string() + ": cannot open the database: " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    exec(db_, file_, "PRAGMA foreign_keys=ON; PRAGMA synchronous=NORMAL;");
    migrate(db_, file_);
    exec(db_, file_, "PRAGMA journal_mode=WAL;");
    Statement q(db_, file_, "SELECT epoch FROM identity");
    if (!q.step() || q.integer(0) <= 0) throw StoreError(file.string() + ": the database has no identity (epoch)");
    epoch_ = static_cast<std::uint64_t>(q.integer(0));
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

std::int64_t JobStore::create_job(const std::string& name, const nlohmann::json& settings, const Dataset& dataset,
                                  bool with_images) {
  Transaction tx(db_, file_, &timing_);
  Statement insert(db_, file_, "INSERT INTO jobs (name, settings, dataset_kind) VALUES (?, ?, ?)");
  insert.bind(1, name)
      .bind(2, settings.dump())
      .bind(3, std::string(dataset.kind == TargetKind::mask ? "mask" : "image"));
  insert.step();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  std::int64_t index = 0;
  for (const auto* part : {&dataset.train, &dataset.validation}) {
    if (!with_images) continue;
    const std::string role = part == &dataset.train ? "train" : "validation";
    for (const Sample& s : *part) {
      Statement row(db_, file_, "INSERT INTO shards VALUES (?, ?, ?, ?, ?, ?, ?)");
      row.bind(1, id).bind(2, index++).bind(3, role).bind(4, s.name);
      row.bind_blob(5, png_of(s.frame, s.name + " (image)"))
          .bind_blob(6, png_of(target8(s, dataset.kind), s.name + " (target)"));
      if (!planes_are_frames(s.frame, s.planes)) row.bind_blob(7, pack_planes(s.planes));  // else NULL
      row.step();
    }
  }
  tx.commit();
  return id;
}

std::vector<JobRecord> JobStore::jobs() const {
  Statement q(db_, file_, (std::string(kJobColumns) + " ORDER BY id").c_str());
  std::vector<JobRecord> out;
  while (q.step()) out.push_back(record_of(q, file_));
  return out;
}

std::optional<JobRecord> JobStore::job(std::int64_t id) const {
  Statement q(db_, file_, (std::string(kJobColumns) + " WHERE id = ?").c_str());
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return record_of(q, file_);
}

void JobStore::set_state(std::int64_t id, JobState state) {
  Statement q(db_, file_, "UPDATE jobs SET state = ? WHERE id = ?");
  q.bind(1, std::string(to_string(state))).bind(2, id);
  q.step();
  if (sqlite3_changes(db_) != 1) throw StoreError(file_.string() + ": no job " + std::to_string(id));
}

TargetKind JobStore::dataset_kind(std::int64_t id) const {
  Statement kind(db_, file_, "SELECT dataset_kind FROM jobs WHERE id = ?");
  kind.bind(1, id);
  if (!kind.step()) throw StoreError(file_.string() + ": no job " + std::to_string(id));
  return kind.text(0) == "mask" ? TargetKind::mask : TargetKind::image;
}

std::vector<EncodedShard> JobStore::shards(std::int64_t id) const {
  Statement q(db_, file_,
              "SELECT idx, role, name, image_png, target_png, planes FROM shards WHERE job_id = ? ORDER BY idx");
  q.bind(1, id);
  std::vector<EncodedShard> out;
  while (q.step()) out.push_back({q.integer(0), q.text(1) == "validation", q.text(2), q.blob(3), q.blob(4), q.blob(5)});
  return out;
}

Dataset JobStore::load_dataset(std::int64_t id) const {
  const auto record = job(id);
  if (!record) throw StoreError(file_.string() + ": no job " + std::to_string(id));
  Dataset d;
  d.name = record->name;
  d.kind = dataset_kind(id);
  Statement q(db_, file_, "SELECT role, name, image_png, target_png, planes FROM shards WHERE job_id = ? ORDER BY idx");
  q.bind(1, id);
  while (q.step()) {
    Sample s;
    s.name = q.text(1);
    const std::string shard = file_.string() + ": job " + std::to_string(id) + ": shard " + s.name;
    cv::Mat target;
    try {
      // Stored after the transport's checks, but the file may have been changed since: bounded as a shared image.
      s.frame = image_input::decode_image(q.blob(2), cv::IMREAD_UNCHANGED);
      target = image_input::decode_image(q.blob(3), cv::IMREAD_UNCHANGED);
    } catch (const image_input::ImageFileError& e) {
      throw StoreError(shard + " is corrupt: " + e.what());
    }
    if (target.type() != CV_8UC1 || target.size() != s.frame.size()) throw StoreError(shard + " is corrupt");
    const std::vector<unsigned char> planes = q.blob(4);
    try {
      s.planes = planes.empty() ? frame_to_planes(s.frame) : unpack_planes(planes, s.frame.size(), shard + ": planes");
    } catch (const std::invalid_argument& e) {
      throw StoreError(e.what());
    }
    if (d.kind == TargetKind::mask)
      s.target = target;
    else
      target.convertTo(s.target, CV_32F);
    (q.text(0) == "train" ? d.train : d.validation).push_back(std::move(s));
  }
  return d;
}

namespace {

// WAL with synchronous=NORMAL survives a killed process but may lose its last commits to a power cut, which
// is cheap for counters and history, which the next tick writes again. A best is what a job exists for, and
// the island that sent it has been told it is kept, so that one commit is synced to disk (FULL).
class FullySynced {
 public:
  FullySynced(sqlite3* db, const std::filesystem::path& file) : db_(db) { exec(db, file, "PRAGMA synchronous=FULL"); }
  ~FullySynced() { sqlite3_exec(db_, "PRAGMA synchronous=NORMAL", nullptr, nullptr, nullptr); }

 private:
  sqlite3* db_;
};

}  // namespace

bool JobStore::record_best(std::int64_t id, const StoredBest& best) {
  const FullySynced durable(db_, file_);
  Transaction tx(db_, file_, &timing_);
  Statement last(db_, file_, "SELECT fitness, seq FROM bests WHERE job_id = ? ORDER BY seq DESC LIMIT 1");
  last.bind(1, id);
  std::int64_t seq = 0;
  if (last.step()) {
    if (!(best.fitness < last.real(0))) return false;
    seq = last.integer(1) + 1;
  }
  Statement insert(db_, file_,
                   "INSERT INTO bests (job_id, seq, genome, fitness, evaluations, seconds) VALUES (?, ?, ?, ?, ?, ?)");
  insert.bind(1, id).bind(2, seq).bind(3, genome_to_json(best.genome).dump()).bind(4, best.fitness);
  insert.bind(5, static_cast<std::int64_t>(best.evaluations)).bind(6, best.seconds);
  insert.step();
  tx.commit();
  return true;
}

namespace {

StoredBest best_of(const Statement& q, const std::filesystem::path& file) {
  StoredBest b;
  try {
    b.genome = genome_from_json(parse_bounded_json(q.text(0)));
  } catch (const std::exception& e) {
    throw StoreError(file.string() + ": a stored genome is corrupt: " + e.what());
  }
  b.fitness = q.real(1);
  b.evaluations = static_cast<std::uint64_t>(q.integer(2));
  b.seconds = q.real(3);
  return b;
}

}  // namespace

std::optional<StoredBest> JobStore::best(std::int64_t id) const {
  Statement q(db_, file_,
              "SELECT genome, fitness, evaluations, seconds FROM bests WHERE job_id = ? ORDER BY seq DESC LIMIT 1");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return best_of(q, file_);
}

std::vector<StoredBest> JobStore::best_history(std::int64_t id) const {
  Statement q(db_, file_, "SELECT genome, fitness, evaluations, seconds FROM bests WHERE job_id = ? ORDER BY seq");
  q.bind(1, id);
  std::vector<StoredBest> out;
  while (q.step()) out.push_back(best_of(q, file_));
  return out;
}

void JobStore::save_progress(std::int64_t id, const JobProgress& p, const std::vector<SyncRecord>& new_syncs) {
  Transaction tx(db_, file_, &timing_);
  Statement save(db_, file_, "INSERT OR REPLACE INTO progress VALUES (?, ?, ?, ?, ?, ?, ?)");
  save.bind(1, id).bind(2, static_cast<std::int64_t>(p.evaluations)).bind(3, p.seconds);
  save.bind(4, static_cast<std::int64_t>(p.rejected_claims)).bind(5, p.stop_reason);
  save.bind(6, p.training_score).bind(7, p.validation_score);
  save.step();
  Statement next(db_, file_, "SELECT COALESCE(MAX(seq) + 1, 0) FROM syncs WHERE job_id = ?");
  next.bind(1, id);
  next.step();
  std::int64_t seq = next.integer(0);
  for (const SyncRecord& r : new_syncs) {
    Statement row(db_, file_, "INSERT INTO syncs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    row.bind(1, id)
        .bind(2, seq++)
        .bind(3, r.seconds)
        .bind(4, static_cast<std::int64_t>(r.evaluations))
        .bind(5, r.island);
    row.bind(6, r.claimed_fitness).bind(7, r.best_fitness).bind(8, r.validation).bind(9, std::int64_t{r.improved});
    row.step();
  }
  tx.commit();
}

JobProgress JobStore::progress(std::int64_t id) const {
  Statement q(
      db_, file_,
      "SELECT evaluations, seconds, rejected_claims, stop_reason, training_score, validation_score FROM progress "
      "WHERE job_id = ?");
  q.bind(1, id);
  JobProgress p;
  if (!q.step()) return p;
  p.evaluations = static_cast<std::uint64_t>(q.integer(0));
  p.seconds = q.real(1);
  p.rejected_claims = static_cast<std::uint64_t>(q.integer(2));
  p.stop_reason = q.text(3);
  p.training_score = q.real(4);
  p.validation_score = q.real(5);
  return p;
}

std::vector<SyncRecord> JobStore::sync_history(std::int64_t id) const {
  Statement q(db_, file_,
              "SELECT seconds, evaluations, island, claimed_fitness, best_fitness, validation, improved FROM syncs "
              "WHERE job_id = ? ORDER BY seq");
  q.bind(1, id);
  std::vector<SyncRecord> out;
  while (q.step())
    out.push_back({q.real(0), static_cast<std::uint64_t>(q.integer(1)), q.text(2), q.real(3), q.real(4), q.real(5),
                   q.integer(6) != 0});
  return out;
}

}  // namespace cgpip
