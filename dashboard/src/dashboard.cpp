#include "cgpip/dashboard/dashboard.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <sys/socket.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "archive.hpp"
#include "cgpip/training/training_report.hpp"
#include "cgpip/training/write_report.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "curves.hpp"
#include "metrics.hpp"
#include "pages.hpp"

namespace cgpip::dashboard {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kApiVersion = 1;

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string content_type(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".json") return "application/json";
  if (ext == ".gz") return "application/gzip";
  if (ext == ".html") return "text/html; charset=utf-8";
  return "text/plain; charset=utf-8";
}

// Default island ids are HOST-PID-K (`cgpip island`); others, e.g. --name, say nothing of host and process.
void host_and_process(const std::string& id, std::string& host, std::string& process) {
  const auto last = id.rfind('-');
  if (last == std::string::npos || last == 0) return;
  const auto before = id.rfind('-', last - 1);
  if (before == std::string::npos || before == 0) return;
  const std::string pid = id.substr(before + 1, last - before - 1);
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return;
  host = id.substr(0, before);
  process = pid;
}

}  // namespace

void parse_listen_address(const std::string& text, std::string& host, int& port) {
  const auto colon = text.rfind(':');
  const std::string port_text = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos && colon > 0) host = text.substr(0, colon);
  if (port_text.empty() || port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("'" + text + "' is not HOST:PORT (e.g. 127.0.0.1:8080)");
  port = std::stoi(port_text);
  if (port > 65535) throw std::invalid_argument("port " + port_text + " is above 65535");
}

struct Dashboard::Impl {
  Impl(Cluster& c, DashboardOptions o) : cluster(c), options(std::move(o)) {}

  Cluster& cluster;
  DashboardOptions options;
  httplib::Server http;
  std::thread thread;
  std::atomic<bool> listening_ended{false};
  int port = 0;

  // Each job's results as `cgpip results` writes them, for the best they were written for.
  struct Views {
    std::uint64_t best_evaluations = 0;
    fs::path dir;
  };
  std::mutex views_mutex;  // held while a job's views are written: one writer at a time
  std::map<std::int64_t, Views> views;

  // The rate of each job's evaluations, from samples at least a second apart.
  struct Rate {
    Clock::time_point at;
    std::uint64_t evaluations = 0;
    double per_second = 0;
  };
  std::mutex rates_mutex;
  std::map<std::int64_t, Rate> rates;

  void say(const std::string& line) const {
    if (options.log) options.log(line);
  }

  double rate_of(const JobStatus& j) {
    std::lock_guard lock(rates_mutex);
    const auto now = Clock::now();
    auto [it, fresh] = rates.try_emplace(j.id, Rate{now, j.evaluations, 0});
    Rate& r = it->second;
    if (j.state != JobState::running) return 0;
    if (fresh && j.seconds > 0) r.per_second = static_cast<double>(j.evaluations) / j.seconds;
    const double dt = std::chrono::duration<double>(now - r.at).count();
    if (dt >= 1.0 && j.evaluations >= r.evaluations) {
      r.per_second = static_cast<double>(j.evaluations - r.evaluations) / dt;
      r.at = now;
      r.evaluations = j.evaluations;
    }
    return r.per_second;
  }

  nlohmann::json jobs_json(const std::vector<JobStatus>& jobs) {
    nlohmann::json out = transport::status_body(jobs);
    for (std::size_t i = 0; i < jobs.size(); ++i) out[i]["evaluations_per_second"] = rate_of(jobs[i]);
    return out;
  }

  std::optional<JobStatus> status_of(std::int64_t id) {
    for (const JobStatus& j : cluster.status())
      if (j.id == id) return j;
    return std::nullopt;
  }

  // The job's results folder for its current best, written when that best is new; nullopt before a best.
  std::optional<fs::path> views_of(std::int64_t id) {
    std::lock_guard lock(views_mutex);
    JobResult result = cluster.result(id, false);
    if (!result.best) return std::nullopt;
    const auto it = views.find(id);
    if (it != views.end() && it->second.best_evaluations == result.best->evaluations) return it->second.dir;
    result = cluster.result(id, true);
    if (!result.best) return std::nullopt;
    const fs::path dir =
        options.cache_dir / ("job-" + std::to_string(id) + "-" + std::to_string(result.best->evaluations));
    const fs::path partial = dir.string() + ".partial";
    fs::remove_all(partial);
    write_report(partial, job_report(result, partial / "dataset"), {true, false});
    if (fs::is_directory(partial / "export"))
      write_tar_gz(partial / "export", "job-" + std::to_string(id) + "-export", partial / "export.tar.gz");
    fs::remove_all(dir);
    fs::rename(partial, dir);
    if (it != views.end()) fs::remove_all(it->second.dir);
    views[id] = {result.best->evaluations, dir};
    say("dashboard: drew job " + std::to_string(id) + "'s best of " + std::to_string(result.best->evaluations) +
        " evaluations");
    return dir;
  }

  std::vector<Family> metric_families() {
    const std::vector<JobStatus> jobs = cluster.status();
    std::vector<Family> out;
    Family by_state{"cgpip_jobs", "Jobs by state", "gauge", {}};
    std::map<std::string, int> states;
    for (const char* s : {"queued", "running", "done", "cancelled", "failed"}) states[s] = 0;
    for (const JobStatus& j : jobs) ++states[std::string(to_string(j.state))];
    for (const auto& [state, n] : states) by_state.samples.push_back({{{"state", state}}, static_cast<double>(n)});
    out.push_back(by_state);

    Family evaluations{"cgpip_job_evaluations_total", "Evaluations of each job", "counter", {}};
    Family rejected{"cgpip_job_rejected_claims_total", "Claims of each job that verification rejected", "counter", {}};
    Family verification{"cgpip_job_verification_seconds_total",
                        "Seconds the server spent verifying claims of each job run in this process",
                        "counter",
                        {}};
    double all = 0, all_rejected = 0;
    for (const JobStatus& j : jobs) {
      const std::vector<std::pair<std::string, std::string>> labels = {{"job", std::to_string(j.id)}, {"name", j.name}};
      evaluations.samples.push_back({labels, static_cast<double>(j.evaluations)});
      rejected.samples.push_back({labels, static_cast<double>(j.rejected_claims)});
      if (const auto snap = cluster.snapshot(j.id))
        verification.samples.push_back({labels, snap->verification_seconds});
      all += static_cast<double>(j.evaluations);
      all_rejected += static_cast<double>(j.rejected_claims);
    }
    out.push_back({"cgpip_evaluations_total", "Evaluations of all jobs", "counter", {{{}, all}}});
    out.push_back(evaluations);
    out.push_back({"cgpip_rejected_claims_total",
                   "Claims that verification rejected, all jobs",
                   "counter",
                   {{{}, all_rejected}}});
    out.push_back(rejected);
    out.push_back(verification);
    out.push_back({"cgpip_live_islands",
                   "Islands that reported recently",
                   "gauge",
                   {{{}, static_cast<double>(cluster.islands().size())}}});
    out.push_back({"cgpip_store_write_seconds_total",
                   "Seconds spent in committed SQLite write transactions",
                   "counter",
                   {{{}, cluster.store().write_seconds()}}});
    out.push_back({"cgpip_store_writes_total",
                   "Committed SQLite write transactions",
                   "counter",
                   {{{}, static_cast<double>(cluster.store().write_commits())}}});
    if (options.more_metrics)
      for (const Metric& m : options.more_metrics()) out.push_back({m.name, m.help, m.type, {{{}, m.value}}});
    return out;
  }

  static std::optional<std::int64_t> job_id(const httplib::Request& req) {
    const std::string& text = req.matches[1];
    if (text.empty() || text.size() > 18) return std::nullopt;
    return std::stoll(text);
  }

  bool authorised(const httplib::Request& req) const {
    if (options.token.empty()) return false;
    const std::string given = req.get_header_value("Authorization");
    const std::string wanted = "Bearer " + options.token;
    // The same time for every wrong token of the right length.
    if (given.size() != wanted.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < given.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ wanted[i]);
    return diff == 0;
  }

  void routes();
};

void Dashboard::Impl::routes() {
  const auto page = [this](const char* path, std::string_view (*text)()) {
    http.Get(path, [text](const httplib::Request&, httplib::Response& res) {
      res.set_content(std::string(text()), "text/html; charset=utf-8");
    });
  };
  page("/", jobs_page);
  page("/islands", islands_page);
  http.Get(R"(/job/(\d+))", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(job_page()), "text/html; charset=utf-8");
  });
  http.Get("/static/style.css", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(style_sheet()), "text/css");
  });
  http.Get("/static/cgpip.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(page_script()), "text/javascript");
  });

  http.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    const nlohmann::json body = {{"version", kApiVersion}, {"jobs", jobs_json(cluster.status())}};
    res.set_content(body.dump(), "application/json");
  });
  http.Get(R"(/api/jobs/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto id = job_id(req);
    const auto j = id ? status_of(*id) : std::nullopt;
    if (!j) return void(res.status = 404);
    nlohmann::json body = jobs_json({*j}).at(0);
    body["version"] = kApiVersion;
    const JobResult r = cluster.result(*id, false);
    body["best_evaluations"] = r.best ? nlohmann::json(r.best->evaluations) : nlohmann::json(nullptr);
    res.set_content(body.dump(), "application/json");
  });
  http.Get(R"(/api/jobs/(\d+)/curve\.svg)", [this](const httplib::Request& req, httplib::Response& res) {
    const auto id = job_id(req);
    if (!id || !status_of(*id)) return void(res.status = 404);
    const JobResult r = cluster.result(*id, false);
    const CurveAxis axis = req.get_param_value("axis") == "seconds" ? CurveAxis::seconds : CurveAxis::evaluations;
    const bool mcc = r.dataset.kind == TargetKind::mask;
    res.set_content(curve_svg(r.history, axis, mcc), "image/svg+xml");
  });
  http.Get(R"(/api/jobs/(\d+)/views)", [this](const httplib::Request& req, httplib::Response& res) {
    const auto id = job_id(req);
    if (!id || !status_of(*id)) return void(res.status = 404);
    const auto dir = views_of(*id);
    nlohmann::json body = {{"version", kApiVersion},
                           {"overlays", nlohmann::json::array()},
                           {"graph", false},
                           {"downloads", nlohmann::json::array()}};
    if (dir) {
      for (const auto& f : files_in(*dir / "overlays")) body["overlays"].push_back(f);
      body["graph"] = fs::exists(*dir / "export" / "graph.svg");
      for (const auto& f : files_in(*dir)) body["downloads"].push_back(f);
      for (const auto& f : files_in(*dir / "export")) body["downloads"].push_back("export/" + f);
    }
    res.set_content(body.dump(), "application/json");
  });
  // Files are served by name from the listings above only, so a request can name no other path.
  const auto serve = [this](const char* pattern, std::function<fs::path(const fs::path&, const std::string&)> where) {
    http.Get(pattern, [this, where](const httplib::Request& req, httplib::Response& res) {
      const auto id = job_id(req);
      if (!id || !status_of(*id)) return void(res.status = 404);
      const auto dir = views_of(*id);
      if (!dir) return void(res.status = 404);
      const std::string name = req.matches.size() > 2 ? std::string(req.matches[2]) : "";
      const fs::path file = where(*dir, name);
      if (file.empty() || !fs::is_regular_file(file)) return void(res.status = 404);
      res.set_content(read_file(file), content_type(file));
    });
  };
  serve(R"(/api/jobs/(\d+)/overlays/([^/]+))", [](const fs::path& dir, const std::string& name) {
    const auto names = files_in(dir / "overlays");
    return std::count(names.begin(), names.end(), name) ? dir / "overlays" / name : fs::path();
  });
  serve(R"(/api/jobs/(\d+)/graph\.svg)",
        [](const fs::path& dir, const std::string&) { return dir / "export" / "graph.svg"; });
  serve(R"(/api/jobs/(\d+)/code)", [](const fs::path& dir, const std::string&) {
    for (const auto& f : files_in(dir / "export"))
      if (f.size() > 10 && f.compare(f.size() - 10, 10, "Filter.cpp") == 0) return dir / "export" / f;
    return fs::path();
  });
  serve(R"(/api/jobs/(\d+)/files/(.+))", [](const fs::path& dir, const std::string& name) {
    const bool in_export = name.rfind("export/", 0) == 0;
    const fs::path folder = in_export ? dir / "export" : dir;
    const std::string file = in_export ? name.substr(7) : name;
    const auto names = files_in(folder);
    return std::count(names.begin(), names.end(), file) ? folder / file : fs::path();
  });

  http.Post(R"(/api/jobs/(\d+)/cancel)", [this](const httplib::Request& req, httplib::Response& res) {
    if (options.token.empty()) {
      res.status = 403;
      return res.set_content("this dashboard was started without --http-token-file: it changes nothing", "text/plain");
    }
    if (!authorised(req)) {
      res.status = 403;
      return res.set_content("wrong or missing token (Authorization: Bearer TOKEN)", "text/plain");
    }
    const auto id = job_id(req);
    const auto j = id ? status_of(*id) : std::nullopt;
    if (!j) return void(res.status = 404);
    cluster.cancel(*id, "cancelled from the dashboard");
    say("dashboard: job " + std::to_string(*id) + " cancelled by " + req.remote_addr);
    res.set_content("cancelled", "text/plain");
  });

  http.Get("/api/islands", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& i : cluster.islands()) {
      std::string host, process;
      host_and_process(i.id, host, process);
      list.push_back({{"id", i.id},
                      {"host", host},
                      {"process", process},
                      {"job", i.job},
                      {"evaluations", i.evaluations},
                      {"evaluations_per_second", i.evaluations_per_second},
                      {"speed", i.speed},
                      {"seconds_since_report", i.seconds_since_report}});
    }
    res.set_content(nlohmann::json{{"version", kApiVersion}, {"islands", list}}.dump(), "application/json");
  });
  http.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(prometheus_text(metric_families()), "text/plain; version=0.0.4; charset=utf-8");
  });

  // A request that throws gets a 500 naming the cause; the server goes on.
  http.set_exception_handler([this](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string why = "unknown error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      why = e.what();
    } catch (...) {}
    say("dashboard: " + req.path + ": " + why);
    res.status = 500;
    res.set_content(why, "text/plain");
  });
  // httplib's default adds SO_REUSEPORT, with which a second server would share the port without a word.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Requests are small: bound them.
  http.set_payload_max_length(64 * 1024);
  http.set_read_timeout(10, 0);
  http.set_write_timeout(30, 0);
}

Dashboard::Dashboard(Cluster& cluster, DashboardOptions options) : impl_(std::make_unique<Impl>(cluster, options)) {
  if (impl_->options.cache_dir.empty()) impl_->options.cache_dir = fs::temp_directory_path() / "cgpip-dashboard";
  fs::create_directories(impl_->options.cache_dir);
  impl_->routes();
  const std::string& host = impl_->options.host;
  impl_->port = impl_->options.port == 0
                    ? impl_->http.bind_to_any_port(host)
                    : (impl_->http.bind_to_port(host, impl_->options.port) ? impl_->options.port : -1);
  if (impl_->port <= 0)
    throw std::runtime_error("the dashboard cannot listen on " + host + ":" + std::to_string(impl_->options.port) +
                             " (in use, or not an address of this machine)");
  impl_->thread = std::thread([this] {
    impl_->http.listen_after_bind();
    impl_->listening_ended = true;
  });
  // stop() before the loop runs would be lost, and the destructor would wait for ever.
  while (!impl_->http.is_running() && !impl_->listening_ended)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Dashboard::~Dashboard() {
  impl_->http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int Dashboard::port() const { return impl_->port; }

std::string Dashboard::address() const { return "http://" + impl_->options.host + ":" + std::to_string(impl_->port); }

}  // namespace cgpip::dashboard
