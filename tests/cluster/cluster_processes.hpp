#pragma once
// What the cluster's process tests share: the cgpip commands on their own DDS domain, `cgpip status --json`,
// the database read as another process sees it, and the logs shown when a test fails.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include "cgpip/process/child_process.hpp"
#include "support/run_cgpip.hpp"

namespace cgpip::test::cluster {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Process = cgpip::ChildProcess;
using cgpip::run_child;

// The cgpip command line, on `domain` over loopback when `dds`.
inline std::vector<std::string> command(std::vector<std::string> args, const std::string& domain, bool dds = true) {
  args.insert(args.begin(), cgpip::test::cgpip_binary());
  if (dds) args.insert(args.end(), {"--domain", domain, "--loopback"});
  return args;
}

inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// `cgpip status --json`, or nullopt when it fails (e.g. while the server is down).
inline std::optional<nlohmann::json> cluster_status(const fs::path& dir, const std::string& domain) {
  const auto r = run_child(command({"status", "--json"}, domain), dir, 30);
  if (r.status != 0) return std::nullopt;
  try {
    auto j = nlohmann::json::parse(r.out);
    if (j.is_array()) return j;
  } catch (const nlohmann::json::exception&) {}
  return std::nullopt;
}

inline const nlohmann::json* find_job(const nlohmann::json& jobs, std::int64_t id) {
  for (const auto& j : jobs)
    if (j.value("id", std::int64_t{-1}) == id) return &j;
  return nullptr;
}

inline std::vector<std::string> islands_of(const nlohmann::json& job) {
  std::vector<std::string> out;
  if (job.contains("islands") && job["islands"].is_array())
    for (const auto& i : job["islands"]) out.push_back(i.get<std::string>());
  return out;
}

inline bool any_island_with_prefix(const nlohmann::json& jobs, const std::string& prefix) {
  for (const auto& j : jobs)
    for (const auto& i : islands_of(j))
      if (i.rfind(prefix, 0) == 0) return true;
  return false;
}

// The database, read-only, as another process sees it (the server keeps it in WAL mode).
class Db {
 public:
  explicit Db(const fs::path& file) {
    if (sqlite3_open_v2(file.string().c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw std::runtime_error(file.string() + ": " + message);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  // Each job's accepted best fitnesses, in seq order.
  std::vector<double> bests(std::int64_t job) const {
    std::vector<double> out;
    query("SELECT fitness FROM bests WHERE job_id = ? ORDER BY seq", job,
          [&](sqlite3_stmt* s) { out.push_back(sqlite3_column_double(s, 0)); });
    return out;
  }
  std::optional<std::int64_t> evaluations(std::int64_t job) const {
    std::optional<std::int64_t> out;
    query("SELECT evaluations FROM progress WHERE job_id = ?", job,
          [&](sqlite3_stmt* s) { out = sqlite3_column_int64(s, 0); });
    return out;
  }
  std::string state(std::int64_t job) const {
    std::string out;
    query("SELECT state FROM jobs WHERE id = ?", job,
          [&](sqlite3_stmt* s) { out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0)); });
    return out;
  }

 private:
  template <class Row>
  void query(const char* sql, std::int64_t job, Row row) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string(sql) + ": " + sqlite3_errmsg(db_));
    sqlite3_bind_int64(s, 1, job);
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) row(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string(sql) + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_ = nullptr;
};

// On a failing test, shows what the server and the islands logged.
struct LogsOnFailure {
  std::vector<fs::path> files;
  ~LogsOnFailure() {
    if (!std::uncaught_exceptions()) return;
    for (const auto& f : files) {
      if (!fs::exists(f)) continue;
      std::string text = cgpip::read_text_file(f);
      if (text.size() > 6000) text = std::string("...\n").append(text, text.size() - 6000, std::string::npos);
      std::cerr << "----- " << f.filename().string() << " -----\n" << text << "\n";
    }
  }
};

}  // namespace cgpip::test::cluster
