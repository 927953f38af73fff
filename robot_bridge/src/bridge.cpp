#include "cgpip/robot_bridge/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace cgpip::robot_bridge {

namespace {

using cgpip::yarp::epoch_seconds;
using cgpip::yarp::steady_ns;

cgpip::yarp::NameClient make_names(const BridgeOptions& o) {
  return o.yarp ? cgpip::yarp::NameClient(*o.yarp) : cgpip::yarp::NameClient::from_config();
}

std::string reason(const std::exception& e) { return e.what(); }

constexpr cgpip::yarp::Millis kRpcTimeout{3000};  // RpcLink's default

// The message's envelope stamp, or (a sender without envelopes) seq -1 at the time of arrival.
cgpip::yarp::Stamp stamp_of(const cgpip::yarp::Message& m) {
  const auto env = m.envelope();
  const auto stamp = env ? cgpip::yarp::Stamp::parse(*env) : std::nullopt;
  return stamp ? *stamp : cgpip::yarp::Stamp{-1, epoch_seconds()};
}

}  // namespace

// One input stream, connected as YARP modules connect theirs: a named input port of ours (e.g.
// /cgpip/bridge/cam/left:i) that the source is asked to send to, with the [add] admin command that
// `yarp connect SOURCE PORT fast_tcp` sends. YARP's tools then see the connection by name, and `yarp disconnect`
// cuts it: the reader leaves a connection that its source closed on purpose (it said goodbye and is still
// registered where it was) cut, and says so, until the source restarts or someone connects it again; frames
// that anyone connects to the port are read too. A connection that breaks off (a crash, a cut network, a
// malformed stream) or falls silent is made again. A source that takes no admin commands is read through a
// reverse connection under the port's name instead (ROBOT-INTERFACES.md 1c, 'r').
class Bridge::Reader {
 public:
  // The message, and the source's YARP version as its connection has told it so far.
  using Handler = std::function<void(const cgpip::yarp::Message&, cgpip::yarp::YarpVersion)>;
  Reader(Bridge& bridge, std::string source, std::string port_name, Handler on_message)
      : bridge_(bridge), source_(std::move(source)), name_(std::move(port_name)), on_message_(std::move(on_message)) {
    cgpip::yarp::Port::Options po = bridge_.port_options();
    po.queue_limit = 8;  // frames are wanted new: a backlog of old ones is dropped
    po.on_input_closed = [this](const std::string& sender, bool goodbye) {
      if (sender == source_) (goodbye ? goodbyes_ : breaks_)++;
    };
    port_ = std::make_unique<cgpip::yarp::Port>(name_, &bridge_.names_, po);
    thread_ = std::thread([this] { loop(); });
  }
  ~Reader() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    port_->close();
  }
  // Lets all readers wind down at once before they are joined one by one.
  void request_stop() { stop_ = true; }

 private:
  static constexpr cgpip::yarp::Millis kSlice{200};  // how often a wait checks for stop

  std::optional<cgpip::yarp::Contact> registration() {
    try {
      return bridge_.names_.query(source_);
    } catch (const std::exception&) {
      return std::nullopt;  // the name server is away: as if the source were
    }
  }
  // Frames someone else connected to our port; returns whether one came within t.
  bool drain(cgpip::yarp::Millis t) {
    auto r = port_->read(t);
    if (!r) return false;
    on_message_(r->message, r->version);
    while ((r = port_->read(cgpip::yarp::Millis(0)))) on_message_(r->message, r->version);
    return true;
  }
  void connected(bool how_pushed) {
    if (connected_before_) {
      ++bridge_.reconnects_;
      bridge_.log("reconnected to " + source_ + (how_pushed ? "" : " (reverse)"));
    } else {
      bridge_.log("reading " + source_ + " on " + name_ + (how_pushed ? "" : " (reverse: it takes no admin commands)"));
    }
    connected_before_ = true;
    warned_ = false;
  }
  void broke_off() { bridge_.log(source_ + " closed the connection (a frame in flight is lost); reconnecting"); }
  // True (and said) once nothing came for `silence` since `last`.
  bool silent_since(std::chrono::steady_clock::time_point last) {
    if (std::chrono::steady_clock::now() - last <= bridge_.options_.silence) return false;
    bridge_.log("nothing from " + source_ + " for " + std::to_string(bridge_.options_.silence.count()) +
                " ms; reconnecting");
    return true;
  }
  // A connection that its source closed on purpose stays cut while the source stays where it was.
  void closed_by_source(const cgpip::yarp::Contact& at) {
    if (registration() == at) {
      cut_at_ = at;
      bridge_.log(source_ + " stopped sending to " + name_ +
                  " (the connection was removed, e.g. by yarp disconnect); not connecting again until " + source_ +
                  " restarts or `yarp connect " + source_ + " " + name_ + " fast_tcp` is run");
    } else {
      bridge_.log(source_ + " closed its port; connecting again when it is back");
    }
  }

  void loop() {
    while (!stop_) {
      const auto at = registration();
      if (!at || (cut_at_ && *at == *cut_at_)) {
        if (!at && !warned_) bridge_.log("cannot find " + source_ + " (not registered); retrying");
        warned_ = warned_ || !at;
        drain(cgpip::yarp::Millis(500));
        continue;
      }
      cut_at_.reset();
      bool takes_admin = true;
      try {
        auto admin = cgpip::yarp::OutputConnection::open(
            *at, "admin", {cgpip::yarp::Carrier::tcp, bridge_.options_.yarp_version, cgpip::yarp::Millis(2000)});
        const auto reply = admin.admin(cgpip::yarp::Bottle{cgpip::yarp::vocab("add"), "fast_tcp:/" + name_});
        admin.close();
        if (reply.empty() || !reply[0].is_int32() || reply[0].as_int32() != 0) {
          if (!warned_) bridge_.log(source_ + " refused to send to " + name_ + ": " + reply.to_text() + "; retrying");
          warned_ = true;
          drain(cgpip::yarp::Millis(500));
          continue;
        }
      } catch (const cgpip::yarp::NetworkError&) {
        takes_admin = false;  // it hung up on the admin command, or the connection failed: try reading in reverse
      } catch (const cgpip::yarp::ProtocolError&) {
        takes_admin = false;
      }
      if (stop_) break;
      if (takes_admin)
        serve_pushed(*at);
      else
        serve_reverse(*at);
    }
  }

  void serve_pushed(const cgpip::yarp::Contact& at) {
    connected(true);
    auto last = std::chrono::steady_clock::now();
    std::uint64_t goodbyes = goodbyes_, breaks = breaks_;
    while (!stop_) {
      if (drain(kSlice)) last = std::chrono::steady_clock::now();
      const auto inputs = port_->inputs();
      const bool still = std::find(inputs.begin(), inputs.end(), source_) != inputs.end();
      if (goodbyes_ != goodbyes && !still) return closed_by_source(at);
      if (breaks_ != breaks && !still) return broke_off();
      goodbyes = goodbyes_;
      breaks = breaks_;
      if (silent_since(last)) return;
    }
  }

  void serve_reverse(const cgpip::yarp::Contact& at) {
    std::optional<cgpip::yarp::StreamReader> reader;
    try {
      reader = cgpip::yarp::StreamReader::open(
          at, name_, {cgpip::yarp::Carrier::fast_tcp, bridge_.options_.yarp_version, cgpip::yarp::Millis(2000)});
    } catch (const std::exception& e) {
      if (!warned_) bridge_.log("cannot connect to " + source_ + ": " + reason(e) + "; retrying");
      warned_ = true;
      drain(cgpip::yarp::Millis(500));
      return;
    }
    connected(false);
    auto last = std::chrono::steady_clock::now();
    while (!stop_) {
      try {
        // A short timeout keeps stop() prompt; a timeout only ever fires between messages here, because a
        // source sends each message in one go. A source that stalls inside a message is silent for
        // `silence` and is reconnected, which resynchronises the framing.
        auto m = reader->read(kSlice);
        if (!m) {
          if (reader->said_goodbye())
            closed_by_source(at);
          else
            broke_off();
          break;
        }
        last = std::chrono::steady_clock::now();
        on_message_(*m, reader->version());
      } catch (const cgpip::yarp::TimeoutError&) {
        if (silent_since(last)) break;
      } catch (const std::exception& e) {
        ++bridge_.bad_frames_;
        bridge_.log("bad frame from " + source_ + ": " + reason(e) + "; skipped, reconnecting");
        break;
      }
    }
    reader->close();
  }

  Bridge& bridge_;
  std::string source_, name_;
  Handler on_message_;
  std::unique_ptr<cgpip::yarp::Port> port_;
  std::atomic<std::uint64_t> goodbyes_{0}, breaks_{0};
  std::optional<cgpip::yarp::Contact> cut_at_;  // where the source was when it cut us on purpose
  bool connected_before_ = false, warned_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

Bridge::Bridge(BridgeOptions options)
    : options_(std::move(options)),
      names_(make_names(options_)),
      world_link_(names_, "/MoBeE/world", "/cgpip/bridge/world", kRpcTimeout, cgpip::yarp::Carrier::tcp,
                  options_.yarp_version),
      hand_link_(names_, "/MoBeE/" + options_.part + "/rpc", "/cgpip/bridge/hand", kRpcTimeout,
                 cgpip::yarp::Carrier::tcp, options_.yarp_version),
      grasper_link_(names_, "/" + options_.robot + "/" + options_.part + "/grasp", "/cgpip/bridge/grasper", kRpcTimeout,
                    cgpip::yarp::Carrier::tcp, options_.yarp_version),
      world_(world_link_.as_rpc(), options_.world, options_.log),
      grasp_(hand_link_.as_rpc(), grasper_link_.as_rpc(), options_.grasp, options_.log),
      pairer_(options_.pairing) {
  start_ns_ = steady_ns();
  if (options_.left_port.empty()) options_.left_port = "/" + options_.robot + "/cam/left";
  if (options_.right_port.empty()) options_.right_port = "/" + options_.robot + "/cam/right";
  if (!options_.localiser.empty())
    estimator_ = learned_estimator(options_.localiser);
  else if (!options_.calibration.empty())
    estimator_ = geometric_estimator(options_.calibration);
  else if (options_.calibration_value)
    estimator_ = geometric_estimator(*options_.calibration_value);
  log(estimator_ ? "localising by " + estimator_->describe() : "no localiser or calibration: blobs only, no 3D");
  if (!options_.record.empty()) {
    recorder_.emplace(options_.record, options_.record_interval);
    log("recording frames and masks to " + options_.record.string());
  }
  for (const auto& [name, dir] : options_.filters) filters_[name] = make_filter(name, dir);
  for (const auto& t : options_.targets) world_.define(t, true);

  control_ = std::make_unique<cgpip::yarp::Port>("/cgpip/bridge/rpc", &names_, port_options());
  control_->set_replier(
      [this](const cgpip::yarp::Bottle& request, const cgpip::yarp::Received&) { return control(request); });
  // A YARP RPC port runs a command that expects no reply too (`yarp write` sends 'D'); the port queues those
  // (the answered 'd' requests as well, which are done already), and this thread runs them and logs the result.
  control_reader_ = std::thread([this] {
    while (!stopping_) {
      std::optional<cgpip::yarp::Received> r = control_->read(cgpip::yarp::Millis(100));
      if (!r || r->message.command.key != 'D') continue;
      try {
        const cgpip::yarp::Bottle reply = control(r->bottle());
        log("control from " + r->sender + " (no reply expected): " + reply.to_text());
      } catch (const std::exception& e) {
        log("control from " + r->sender + " (no reply expected): not run: " + e.what());
      }
    }
  });

  const std::string r = "/" + options_.robot;
  readers_.push_back(
      std::make_unique<Reader>(*this, options_.left_port, "/cgpip/bridge/cam/left:i",
                               [this, p = options_.left_port](const cgpip::yarp::Message& m, cgpip::yarp::YarpVersion) {
                                 on_camera(true, m, p);
                               }));
  readers_.push_back(
      std::make_unique<Reader>(*this, options_.right_port, "/cgpip/bridge/cam/right:i",
                               [this, p = options_.right_port](const cgpip::yarp::Message& m,
                                                               cgpip::yarp::YarpVersion) { on_camera(false, m, p); }));
  if (estimator_) {
    readers_.push_back(std::make_unique<Reader>(
        *this, r + "/head/state:o", "/cgpip/bridge/head/state:i",
        [this, p = r + "/head/state:o"](const cgpip::yarp::Message& m, cgpip::yarp::YarpVersion v) {
          on_state(true, m, v, p);
        }));
    readers_.push_back(std::make_unique<Reader>(
        *this, r + "/torso/state:o", "/cgpip/bridge/torso/state:i",
        [this, p = r + "/torso/state:o"](const cgpip::yarp::Message& m, cgpip::yarp::YarpVersion v) {
          on_state(false, m, v, p);
        }));
  }
}

Bridge::~Bridge() {
  stopping_ = true;
  stop_readers();  // joins them before anything they use goes away
  if (control_reader_.joinable()) control_reader_.join();
  if (control_) control_->close();
}

cgpip::yarp::Port::Options Bridge::port_options() const {
  cgpip::yarp::Port::Options po;
  po.host = options_.host;
  po.version = options_.yarp_version;
  return po;
}

double Bridge::now() const { return (steady_ns() - start_ns_) * 1e-9; }

std::unique_ptr<Bridge::Filter> Bridge::make_filter(const std::string& name, const std::filesystem::path& dir) {
  if (name.empty() || name.find_first_of("/ \t") != std::string::npos)
    throw std::invalid_argument("filter name '" + name + "' must be one word without '/'");
  log("deploying " + name + " from " + dir.string());
  deploy::DeployedFilter d = deploy::deploy_filter(dir, options_.deploy);  // throws if it fails verification
  log("deployed " + name + ": " + d.plugin.name() + " (verified against the interpreter)");
  auto f = std::make_unique<Filter>(Filter{name, dir, d.plugin, nullptr, nullptr});
  f->mask = std::make_unique<cgpip::yarp::Port>("/cgpip/" + name + "/mask:o", &names_, port_options());
  f->position = std::make_unique<cgpip::yarp::Port>("/cgpip/" + name + "/position:o", &names_, port_options());
  return f;
}

void Bridge::on_camera(bool left, const cgpip::yarp::Message& m, const std::string& port) {
  ++frames_;
  StampedFrame f;
  try {
    f.image = cgpip::yarp::decode_image(m.payload);
  } catch (const std::exception& e) {
    // The framing was intact (the message was read whole), so the stream goes on with the next frame.
    ++bad_frames_;
    log("bad frame from " + port + ": " + reason(e) + "; skipped");
    return;
  }
  f.stamp = stamp_of(m);
  {
    std::lock_guard lock(input_mutex_);
    if (left)
      pairer_.push_left(std::move(f));
    else
      pairer_.push_right(std::move(f));
  }
  input_cv_.notify_one();
}

void Bridge::on_state(bool head, const cgpip::yarp::Message& m, cgpip::yarp::YarpVersion version,
                      const std::string& port) {
  State s;
  try {
    const cgpip::yarp::Bottle b = cgpip::yarp::Bottle::decode(m.payload, version);
    for (const auto& v : b) s.values.push_back(v.as_double());
    if (s.values.size() != (head ? 6u : 3u))
      throw cgpip::yarp::ProtocolError(std::to_string(s.values.size()) + " joints, expected " + (head ? "6" : "3"));
  } catch (const std::exception& e) {
    ++bad_frames_;
    log("bad state from " + port + ": " + reason(e) + "; skipped");
    return;
  }
  s.stamp = stamp_of(m);
  std::lock_guard lock(input_mutex_);
  auto& q = head ? head_ : torso_;
  q.push_back(std::move(s));
  while (q.size() > 64) q.pop_front();
}

std::optional<localise::Pose> Bridge::pose_for(const cgpip::yarp::Stamp& stamp) const {
  // The state of the same instant (equal seq, as the robot's and the simulator's ports stamp them), else the
  // nearest in time: the head moves slowly compared with the frame rate.
  auto pick = [&](const std::deque<State>& q) -> const State* {
    const State* best = nullptr;
    for (const auto& s : q) {
      if (stamp.seq >= 0 && s.stamp.seq == stamp.seq && std::abs(s.stamp.time - stamp.time) < 0.5) return &s;
      if (!best || std::abs(s.stamp.time - stamp.time) < std::abs(best->stamp.time - stamp.time)) best = &s;
    }
    return best && std::abs(best->stamp.time - stamp.time) < 0.5 ? best : nullptr;
  };
  std::lock_guard lock(input_mutex_);
  const State *h = pick(head_), *t = pick(torso_);
  if (!h || !t) return std::nullopt;
  localise::Pose p;
  for (int i = 0; i < 6; ++i) p.head[i] = h->values[i];
  for (int i = 0; i < 3; ++i) p.torso[i] = t->values[i];
  return p;
}

void Bridge::process(const StereoPair& pair) {
  const double t = now();
  const auto pose = estimator_ ? pose_for(pair.left.stamp) : std::nullopt;
  if (estimator_ && !pose && !warned_no_state_) {
    log("no head/torso state for frame " + pair.left.stamp.text() + " yet: not localising");
    warned_no_state_ = true;
  }
  if (pose) warned_no_state_ = false;
  const std::string envelope = pair.left.stamp.text();
  std::lock_guard lock(mutex_);
  ++stats_.pairs;
  for (auto& [name, f] : filters_) {
    cv::Mat ml, mr;
    try {
      ml = f->plugin.run(pair.left.image);
      mr = f->plugin.run(pair.right.image);
    } catch (const std::exception& e) {
      log(name + ": filter failed on frame " + envelope + ": " + reason(e));
      continue;
    }
    const auto bl = find_blobs(ml, options_.min_area), br = find_blobs(mr, options_.min_area);
    f->mask->write_message(cgpip::yarp::image_message(ml, envelope));
    if (!bl.empty()) {
      cgpip::yarp::Bottle pos{bl[0].bottom_centre.x, bl[0].bottom_centre.y};
      if (!br.empty()) {
        pos.add(br[0].bottom_centre.x);
        pos.add(br[0].bottom_centre.y);
      }
      f->position->write(pos, envelope);
    }
    if (recorder_) {
      try {
        recorder_->record(name, "left", pair.left.image, ml, epoch_seconds());
      } catch (const std::exception& e) {
        log("recording: " + reason(e));
      }
    }
    if (pose && !bl.empty() && !br.empty()) {
      const auto p =
          estimator_->locate({bl[0].centroid.x, bl[0].centroid.y}, {br[0].centroid.x, br[0].centroid.y}, *pose);
      if (p && p->allFinite()) {
        ++stats_.localised;
        world_.observe(name, *p, t);
      }
    }
  }
  world_.update(t);
  std::optional<std::pair<std::string, Eigen::Vector3d>> target;
  if (auto o = world_.target()) target = std::make_pair(o->filter, o->position);
  grasp_.update(target, t);
}

// "pairing: 97.0% of frames paired (tolerance 16.7 ms, half the measured frame period of 33.3 ms)"
std::string Bridge::pairing_report() {
  std::lock_guard lock(input_mutex_);
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  const double rate = pairer_.frames() ? 200.0 * static_cast<double>(pairer_.pairs()) / pairer_.frames() : 0;
  s << "pairing: " << rate << "% of frames paired (tolerance " << 1000 * pairer_.tolerance() << " ms";
  if (options_.pairing.time_tolerance > 0)
    s << ", fixed)";
  else if (pairer_.frame_period() > 0)
    s << ", half the measured frame period of " << 1000 * pairer_.frame_period() << " ms)";
  else
    s << ", until the frame period is measured)";
  return s.str();
}

void Bridge::run(const std::atomic<bool>* stop) {
  const auto begin = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(); };
  double reported = 0;
  while (!quit_ && !(stop && *stop) && !(options_.seconds > 0 && elapsed() >= options_.seconds)) {
    if (elapsed() - reported >= 10) {
      if (reported > 0) log(pairing_report());
      reported = elapsed();
    }
    std::optional<StereoPair> pair;
    {
      std::unique_lock lock(input_mutex_);
      input_cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return (pair = pairer_.pop()).has_value(); });
    }
    if (pair) {
      const auto t = steady_ns();
      process(*pair);
      std::lock_guard lock(mutex_);
      stats_.busy_seconds += (steady_ns() - t) * 1e-9;
      last_pair_ = now();
    } else {
      // No pair now. Between the pairs of a stream this is the normal wait, and objects go unseen as usual; with
      // no pair for longer (a camera away, pairing failing) the bridge is not looking, and that time does not
      // count towards forgetting an object. A target may still go away, so the grasp's timers run on.
      std::lock_guard lock(mutex_);
      world_.update(now(), now() - last_pair_ < kBlindAfter);
      std::optional<std::pair<std::string, Eigen::Vector3d>> target;
      if (auto o = world_.target()) target = std::make_pair(o->filter, o->position);
      grasp_.update(target, now());
    }
    std::lock_guard lock(mutex_);
    stats_.seconds = elapsed();
  }
  {
    std::lock_guard lock(mutex_);
    grasp_.release("bridge stopping");
    world_.clear();
    std::ostringstream s;
    s.precision(3);
    s << "stopping after " << stats_.seconds << " s: " << stats_.pairs << " stereo pairs (" << stats_.pairs_per_second()
      << " per second, " << stats_.ms_per_pair() << " ms each), " << bad_frames_ << " bad frames, " << reconnects_
      << " reconnects";
    log(s.str());
  }
  log(pairing_report());
  // The readers would otherwise go on reconnecting (and saying so) to a robot nobody processes any more.
  stop_readers();
}

void Bridge::stop_readers() {
  for (auto& r : readers_) r->request_stop();
  readers_.clear();
}

BridgeStats Bridge::stats() const {
  std::lock_guard lock(mutex_);
  BridgeStats s = stats_;
  s.frames = frames_;
  s.bad_frames = bad_frames_;
  s.reconnects = reconnects_;
  return s;
}

std::vector<std::string> Bridge::filter_names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [n, f] : filters_) out.push_back(n);
  return out;
}

// Why `add` may not deploy from `dir`, or empty: it must be, once links and ".." are resolved, one of the
// allowed folders or inside one.
std::string Bridge::not_allowed(const std::filesystem::path& dir) const {
  if (options_.allowed_dirs.empty())
    return "add is off: start the bridge with --allow-dir DIR to allow filters from DIR";
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(dir, ec);
  if (ec) return "no folder " + dir.string() + " (" + ec.message() + ")";
  for (const std::filesystem::path& root : options_.allowed_dirs) {
    const std::filesystem::path allowed = std::filesystem::canonical(root, ec);
    if (ec) continue;
    const auto [a, r] = std::mismatch(allowed.begin(), allowed.end(), real.begin(), real.end());
    if (a == allowed.end()) return {};
  }
  return dir.string() + " is not inside a folder the bridge allows (--allow-dir)";
}

cgpip::yarp::Bottle Bridge::control(const cgpip::yarp::Bottle& request) {
  if (request.empty()) return cgpip::yarp::Bottle{"error", "empty command; try list, add, del, def, quit"};
  const std::string cmd = reply_word(request[0]);
  auto arg = [&](std::size_t i) { return i < request.size() ? reply_word(request[i]) : std::string(); };
  log("control: " + request.to_text());
  if (cmd == "list") {
    std::lock_guard lock(mutex_);
    cgpip::yarp::Bottle reply;
    for (const auto& [n, f] : filters_) {
      cgpip::yarp::Bottle item{"filter", n, f->dir.string()};
      if (auto o = world_.object(n)) {
        item.add(o->name.empty() ? std::string("unseen") : o->name);
        item.add(o->target ? "tgt" : "obs");
        if (!o->name.empty()) {
          item.add(o->position.x());
          item.add(o->position.y());
          item.add(o->position.z());
        }
      } else {
        item.add("unseen");
        item.add("obs");
      }
      reply.add(item);
    }
    return reply;
  }
  if (cmd == "add") {
    const std::string name = arg(1), dir = arg(2);
    if (name.empty() || dir.empty()) return cgpip::yarp::Bottle{"error", "usage: add NAME FILTER_DIR"};
    if (const std::string why = not_allowed(dir); !why.empty()) {
      log("refused filter " + name + ": " + why);
      return cgpip::yarp::Bottle{"error", why};
    }
    {
      std::lock_guard lock(mutex_);
      if (filters_.count(name)) return cgpip::yarp::Bottle{"error", "filter " + name + " exists; del it first"};
      if (!adding_.insert(name).second) return cgpip::yarp::Bottle{"error", "filter " + name + " is being added"};
    }
    try {
      auto f = make_filter(name, dir);  // compiling takes seconds: outside the lock, so frames go on
      std::lock_guard lock(mutex_);
      adding_.erase(name);
      filters_[name] = std::move(f);
      return cgpip::yarp::Bottle{"ok", "added " + name};
    } catch (const std::exception& e) {
      {
        std::lock_guard lock(mutex_);
        adding_.erase(name);
      }
      log("refused filter " + name + ": " + reason(e));
      return cgpip::yarp::Bottle{"error", std::string(e.what())};
    }
  }
  if (cmd == "del") {
    const std::string name = arg(1);
    std::unique_ptr<Filter> gone;
    {
      std::lock_guard lock(mutex_);
      auto it = filters_.find(name);
      if (it == filters_.end()) return cgpip::yarp::Bottle{"error", "no filter " + name};
      gone = std::move(it->second);
      filters_.erase(it);
      world_.forget(name);
    }
    gone.reset();  // closes and unregisters its ports
    log("removed filter " + name);
    return cgpip::yarp::Bottle{"ok", "removed " + name};
  }
  if (cmd == "def") {
    const std::string name = arg(1), type = arg(2);
    if (type != "tgt" && type != "obs") return cgpip::yarp::Bottle{"error", "usage: def NAME tgt|obs"};
    std::lock_guard lock(mutex_);
    if (!filters_.count(name)) return cgpip::yarp::Bottle{"error", "no filter " + name};
    world_.define(name, type == "tgt");
    return cgpip::yarp::Bottle{"ok", name + " " + type};
  }
  if (cmd == "quit") {
    quit_ = true;
    return cgpip::yarp::Bottle{"ok", "bye"};
  }
  return cgpip::yarp::Bottle{"error", "unknown command " + cmd + "; try list, add, del, def, quit"};
}

}  // namespace cgpip::robot_bridge
