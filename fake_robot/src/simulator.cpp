#include "cgpip/fake_robot/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <optional>

#include <nlohmann/json.hpp>

#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"

namespace cgpip::fake_robot {

using cgpip::yarp::Bottle;

namespace {

// A free-running right grabber's own frame counter starts elsewhere than the left's, as two devices' do.
constexpr std::int32_t kRightCounterStart = 100000;

using cgpip::yarp::epoch_seconds;
using cgpip::yarp::steady_ns;

nlohmann::json value_json(const cgpip::yarp::Value& v) {
  if (v.is_integer()) return v.as_int64();
  if (v.is_number()) return v.as_double();
  if (v.is_string()) return v.as_string();
  if (v.is_vocab()) return cgpip::yarp::vocab_text(v.as_vocab());
  return v.to_text();
}

nlohmann::json vec_json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// The last three numbers of a request: the position of `mk ... X Y Z` and `set OBJ X Y Z`.
std::optional<Eigen::Vector3d> trailing_position(const Bottle& b) {
  if (b.size() < 4) return std::nullopt;
  const std::size_t n = b.size();
  for (std::size_t i = n - 3; i < n; ++i)
    if (!b[i].is_number()) return std::nullopt;
  return Eigen::Vector3d(b[n - 3].as_double(), b[n - 2].as_double(), b[n - 1].as_double());
}
}  // namespace

// Streams one port from its own thread, always the newest message: a slow or stalled reader then delays only
// its own port (and loses frames, as a YARP reader that falls behind does), never the render loop.
class Simulator::Publisher {
 public:
  explicit Publisher(cgpip::yarp::Port& port) : port_(port) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Publisher() { stop(); }
  void publish(cgpip::yarp::Message m) {
    {
      std::lock_guard lock(mutex_);
      pending_ = std::move(m);
    }
    cv_.notify_one();
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  cgpip::yarp::Port& port() { return port_; }

 private:
  void loop() {
    for (;;) {
      cgpip::yarp::Message m;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stopping_ || pending_.has_value(); });
        if (stopping_) return;
        m = std::move(*pending_);
        pending_.reset();
      }
      port_.write_message(m);  // an output that fails is dropped by the port
    }
  }
  cgpip::yarp::Port& port_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<cgpip::yarp::Message> pending_;
  bool stopping_ = false;
  std::thread thread_;
};

Simulator::Simulator(SimOptions options)
    : options_(std::move(options)),
      scene_(localise::HeadModel(options_.calibration), options_.scene),
      hand_(options_.hand_rest, options_.hand_speed) {}

Simulator::~Simulator() { stop(); }

void Simulator::event(const std::string& line) const {
  if (options_.on_event) options_.on_event(line);
}

double Simulator::now() const { return (steady_ns() - start_steady_ns_) * 1e-9; }

cgpip::yarp::NameServerAddress Simulator::name_server() const {
  if (options_.external_name_server) return *options_.external_name_server;
  if (!name_server_) return {options_.host, options_.yarp_port, "yarp"};
  return name_server_->address();
}

std::vector<std::string> Simulator::port_names() const {
  const std::string r = "/" + options_.robot;
  return {r + "/cam/left", r + "/cam/right",       r + "/head/state:o",   r + "/torso/state:o",
          "/MoBeE/world",  "/MoBeE/right_arm/rpc", r + "/right_arm/grasp"};
}

void Simulator::start() {
  if (running_) return;
  if (!(options_.fps > 0 && options_.fps <= 100)) throw std::invalid_argument("fps must be in (0, 100]");
  if (!(options_.camera_skew >= 0 && options_.camera_skew < 1.0 / options_.fps))
    throw std::invalid_argument("camera skew must be at least 0 and under a frame period (" +
                                std::to_string(1000.0 / options_.fps) + " ms)");
  if (!options_.log.empty()) {
    log_.open(options_.log, std::ios::app);
    if (!log_) throw std::runtime_error(options_.log.string() + ": cannot open the log for writing");
  }
  if (!options_.external_name_server) {
    try {
      name_server_ = std::make_unique<cgpip::yarp::NameServer>(
          cgpip::yarp::NameServer::Options{options_.host, options_.yarp_port, 0});
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot start the name server on " + options_.host + ":" +
                               std::to_string(options_.yarp_port) + ": " + e.what());
    }
  }
  const cgpip::yarp::NameServerAddress ns = name_server();
  names_ = std::make_unique<cgpip::yarp::NameClient>(ns);
  if (!options_.yarp_conf_dir.empty()) {
    std::filesystem::create_directories(options_.yarp_conf_dir);
    const auto conf = options_.yarp_conf_dir / "yarp.conf";
    std::ofstream out(conf);
    out << ns.host << " " << ns.port << " yarp\n";  // NameConfig's one-line form
    if (!out) throw std::runtime_error(conf.string() + ": cannot write");
    event("wrote " + conf.string());
  }
  start_steady_ns_ = steady_ns();
  start_epoch_ = epoch_seconds();

  cgpip::yarp::Port::Options po;
  po.host = options_.host;
  po.timeout = cgpip::yarp::Millis(3000);
  po.version = options_.yarp_version;
  const auto names = port_names();
  try {
    names_->query(names.front());  // an external name server that is not there fails here, naming it
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot reach the name server at " + ns.host + ":" + std::to_string(ns.port) + ": " +
                             e.what());
  }
  for (const auto& n : names) ports_.push_back(std::make_unique<cgpip::yarp::Port>(n, names_.get(), po));
  for (int i = 0; i < 4; ++i) publishers_.push_back(std::make_unique<Publisher>(*ports_[i]));
  last_outputs_.assign(4, {});
  ports_[4]->set_replier([this](const Bottle& b, const cgpip::yarp::Received&) {
    return serve("/MoBeE/world", b, [this](const Bottle& r) { return world_.handle(r); });
  });
  ports_[5]->set_replier([this](const Bottle& b, const cgpip::yarp::Received&) {
    return serve("/MoBeE/right_arm/rpc", b, [this](const Bottle& r) { return hand_.handle(r); });
  });
  ports_[6]->set_replier([this, name = names[6]](const Bottle& b, const cgpip::yarp::Received&) {
    return serve(name, b, [this](const Bottle& r) { return grasper_.handle(r); });
  });
  stopping_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
  event(std::string(name_server_ ? "name server at " : "registered with the name server at ") + ns.host + ":" +
        std::to_string(ns.port) + "; serving " + std::to_string(names.size()) + " ports at " +
        std::to_string(static_cast<int>(options_.fps)) + (options_.fps == static_cast<int>(options_.fps) ? "" : "+") +
        " fps");
}

void Simulator::stop() {
  if (!running_) return;
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  for (auto& p : publishers_) p->stop();
  publishers_.clear();
  for (auto& p : ports_) p->close();  // unregisters while the name server is still up
  ports_.clear();
  names_.reset();
  name_server_.reset();
  {
    std::lock_guard lock(log_mutex_);
    if (log_.is_open()) log_.close();
  }
  running_ = false;
  event("stopped after " + std::to_string(frames_.load()) + " stereo frames and " + std::to_string(requests_.load()) +
        " requests");
}

void Simulator::run() {
  const double period = 1.0 / options_.fps;
  std::int32_t seq = 0;
  double last = 0;
  for (std::int64_t k = 0; !stopping_; ++k) {
    // Ticks on a fixed schedule from the start, so the stream's rate does not drift with the render time.
    const double due = k * period;
    while (!stopping_ && now() < due) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (stopping_) break;
    const double t = now();
    const auto target = world_.target();
    hand_.step(t - last, target ? std::optional<Eigen::Vector3d>(target->position) : std::nullopt);
    last = t;
    try {
      tick(t, seq++);
    } catch (const std::exception& e) {
      // A failure in one frame (e.g. an odd calibration) must not end the stream.
      event(std::string("frame failed: ") + e.what());
    }
  }
}

void Simulator::tick(double t, std::int32_t seq) {
  const localise::Pose pose = scene_.pose_at(t);
  const Eigen::Vector3d object = scene_.object_position(t);
  const std::string envelope = cgpip::yarp::Stamp{seq, start_epoch_ + t}.text();

  // Connections come and go through the ports themselves; say so when they change.
  for (std::size_t i = 0; i < publishers_.size(); ++i) {
    const auto outputs = publishers_[i]->port().outputs();
    if (outputs != last_outputs_[i]) {
      for (const auto& o : outputs)
        if (std::find(last_outputs_[i].begin(), last_outputs_[i].end(), o) == last_outputs_[i].end())
          event(publishers_[i]->port().name() + " -> " + o + " connected");
      for (const auto& o : last_outputs_[i])
        if (std::find(outputs.begin(), outputs.end(), o) == outputs.end())
          event(publishers_[i]->port().name() + " -> " + o + " disconnected");
      last_outputs_[i] = outputs;
    }
  }

  // Render only what someone reads: the cores are shared with the bridge and training.
  const bool left = !last_outputs_[0].empty(), right = !last_outputs_[1].empty();
  if (left || right) {
    std::optional<Scene::View> view_right;
    std::thread right_thread;
    // The right grabber's instant: the left's, or later by the drifting skew (a triangle wave over kSkewCycle).
    const double phase = std::fmod(t / SimOptions::kSkewCycle, 1.0);
    const double t_right = t + options_.camera_skew * (1 - std::abs(2 * phase - 1));
    const std::string envelope_right = options_.camera_skew > 0
                                           ? cgpip::yarp::Stamp{kRightCounterStart + seq, start_epoch_ + t_right}.text()
                                           : envelope;
    if (right)
      right_thread = std::thread([&] {
        view_right = options_.camera_skew > 0
                         ? scene_.render(scene_.object_position(t_right), scene_.pose_at(t_right), localise::Eye::right,
                                         options_.seed * 1000003 + seq * 2 + 1)
                         : scene_.render(object, pose, localise::Eye::right, options_.seed * 1000003 + seq * 2 + 1);
        while (!stopping_ && now() < t_right) std::this_thread::sleep_for(std::chrono::microseconds(500));
      });
    if (left) {
      const Scene::View view = scene_.render(object, pose, localise::Eye::left, options_.seed * 1000003 + seq * 2);
      publishers_[0]->publish(cgpip::yarp::image_message(view.image, envelope));
    }
    if (right_thread.joinable()) right_thread.join();
    if (view_right) publishers_[1]->publish(cgpip::yarp::image_message(view_right->image, envelope_right));
    ++frames_;
  }
  Bottle head, torso;
  for (double q : pose.head) head.add(q);
  for (double q : pose.torso) torso.add(q);
  publishers_[2]->publish(cgpip::yarp::Message::data(head.encode(options_.yarp_version), envelope));
  publishers_[3]->publish(cgpip::yarp::Message::data(torso.encode(options_.yarp_version), envelope));
}

Bottle Simulator::serve(const std::string& port, const Bottle& request,
                        const std::function<Bottle(const Bottle&)>& handler) {
  const Bottle reply = handler(request);
  ++requests_;
  const double t = now();
  const Eigen::Vector3d truth = scene_.object_position(t);
  nlohmann::json j;
  j["time"] = start_epoch_ + t;
  j["t"] = t;
  j["port"] = port;
  j["command"] = request.empty() ? "" : word(request[0]);
  nlohmann::json args = nlohmann::json::array();
  for (std::size_t i = 1; i < request.size(); ++i) args.push_back(value_json(request[i]));
  j["arguments"] = args;
  j["request"] = request.to_text();
  j["reply"] = reply.to_text();
  j["true_position"] = vec_json(truth);
  j["hand"] = vec_json(hand_.position());
  const std::string cmd = j["command"];
  if (port == "/MoBeE/world" && (cmd == "set" || cmd == "mk")) {
    if (auto p = trailing_position(request)) {
      j["position"] = vec_json(*p);
      j["error"] = (*p - truth).norm();
      j["path_distance"] = scene_.path_distance(*p);
    }
  }
  {
    std::lock_guard lock(log_mutex_);
    if (log_.is_open()) log_ << j.dump() << "\n" << std::flush;
  }
  event(port + ": " + request.to_text() + " -> " + reply.to_text());
  return reply;
}

}  // namespace cgpip::fake_robot
