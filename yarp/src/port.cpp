#include "cgpip/yarp/port.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>

namespace cgpip::yarp {

namespace {

// A text-carrier message, all its lines together: a peer could otherwise keep a message open (a bracket that
// never closes) for a thousand lines of a MiB each.
constexpr std::size_t kMaxTextMessageBytes = std::size_t{1} << 20;

// A text-carrier Bottle may continue over several lines while brackets or quotes are open.
std::string complete_text(Socket& s, std::string text, const std::string& who) {
  while (!Bottle::text_is_complete(text)) {
    if (text.size() > kMaxTextMessageBytes) break;
    auto more = s.read_line(kMaxTextMessageBytes);
    if (!more) throw ConnectionClosed(who + " closed inside a message");
    text += "\n" + *more;
  }
  if (text.size() > kMaxTextMessageBytes)
    throw ProtocolError("text message from " + who + " longer than " + std::to_string(kMaxTextMessageBytes) + " bytes");
  return text;
}

// PortCoreInputUnit's answer to `?`, less the `i` command that only YARP's debug builds have.
constexpr const char* kPortCommandHelp =
    "This is a YARP port.  Here are the commands it responds to:\r\n"
    "*       Gives a description of this port\r\n"
    "d       Signals the beginning of input for the port's owner\r\n"
    "do      The same as \"d\" except replies should be suppressed (\"data-only\")\r\n"
    "q       Disconnects\r\n"
    "r       Reverse connection type to be a reader\r\n"
    "/port   Requests to send output to /port\r\n"
    "!/port  Requests to stop sending output to /port\r\n"
    "~/port  Requests to stop receiving input from /port\r\n"
    "a       Signals the beginning of an administrative message\r\n"
    "?       Gives this help\r\n";

Bottle read_text_bottle(Socket& s) {
  auto line = s.read_line(kMaxTextMessageBytes);
  if (!line) throw ConnectionClosed("connection from " + s.peer() + " closed before the message text");
  return Bottle::from_text(complete_text(s, *line, "connection from " + s.peer()));
}

// The process as /proc names it, for [prop] [get] of the port's own name.
std::string process_name() {
  std::ifstream in("/proc/self/comm");
  std::string name;
  std::getline(in, name);
  return name.empty() ? "unknown" : name;
}
std::string process_arguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::replace(all.begin(), all.end(), '\0', ' ');
  while (!all.empty() && all.back() == ' ') all.pop_back();
  if (const auto first = all.find(' '); first != std::string::npos) return all.substr(first + 1);
  return "";
}

}  // namespace

std::pair<std::optional<Carrier>, std::string> split_carrier_target(const std::string& target) {
  const std::size_t at = target.find(":/");
  if (at == std::string::npos) return {std::nullopt, target};
  const auto c = carrier_from_name(target.substr(0, at));
  if (!c) throw ProtocolError("unknown carrier in \"" + target + "\"");
  // "tcp://cap/r": the carrier, ":/", then the port name with its leading '/'.
  return {c, target.substr(at + 2)};
}

Message image_message(const cv::Mat& image, std::optional<std::string> envelope, int quantum) {
  const ImageHeader h = header_for(image, quantum);
  Message m = Message::data(h.encode() + image_pixels(image, h), std::move(envelope));
  m.block_sizes = {kImageHeaderBytes, static_cast<std::size_t>(h.image_size)};
  return m;
}

cv::Mat Received::image(ImageHeader* header) const { return decode_image(message.payload, header); }

// ---------------------------------------------------------------- OutputConnection

OutputConnection OutputConnection::open(const Contact& target, const std::string& sender, ConnectOptions o) {
  if (o.carrier != Carrier::tcp && o.carrier != Carrier::fast_tcp && !carrier_is_text(o.carrier))
    throw NetworkError(std::string("carrier ") + carrier_name(o.carrier) + " is not supported");
  Socket s = Socket::connect(target.host, target.port, o.timeout);
  s.write_all(encode_handshake(o.carrier, sender));
  if (o.carrier == Carrier::tcp || o.carrier == Carrier::fast_tcp) {
    read_yarp_int(s, "handshake reply");  // the receiver's port number, ignored (TcpCarrier)
  } else if (o.carrier == Carrier::text_ack) {
    auto welcome = s.read_line(4096);  // "Welcome <sender>"
    if (!welcome) throw ConnectionClosed(target.name + " at " + s.peer() + " closed during the handshake");
  }
  return OutputConnection(std::move(s), o.carrier, target.name, o.version);
}

OutputConnection OutputConnection::open(NameClient& names, const std::string& port_name, const std::string& sender,
                                        ConnectOptions o) {
  auto c = names.query(port_name);
  if (!c)
    throw NetworkError("port " + port_name + " is not registered with the name server at " + names.host() + ":" +
                       std::to_string(names.port()));
  return open(*c, sender, o);
}

OutputConnection OutputConnection::adopt(Socket socket, Carrier carrier, std::string target, YarpVersion version) {
  return OutputConnection(std::move(socket), carrier, std::move(target), version);
}

OutputConnection::~OutputConnection() {
  try {
    close();
  } catch (...) {}
}

void OutputConnection::write_message(const Message& m) {
  if (carrier_is_text(carrier_))
    throw NetworkError("a text connection to " + target_ + " cannot carry binary messages");
  socket_.write_all(encode_message(m));
  if (carrier_ == Carrier::tcp) read_ack(socket_);
}

void OutputConnection::send_text_command(const std::string& command_line, const Bottle* body) {
  std::string out = command_line + "\r\n";
  if (body) out += body->to_text() + "\r\n";
  socket_.write_all(out);
}

Bottle OutputConnection::read_text_reply() {
  // The reply line(s), then "<ACK>". A receiver with nothing to say may send the ack alone.
  auto line = socket_.read_line(kMaxTextMessageBytes);
  if (!line) throw ConnectionClosed(target_ + " at " + socket_.peer() + " closed before replying");
  if (*line == "<ACK>") return {};
  const std::string text = complete_text(socket_, *line, target_);
  auto ack = socket_.read_line(4096);
  if (!ack || *ack != "<ACK>")
    throw ProtocolError("reply from " + target_ + " not followed by <ACK>" + (ack ? " but \"" + *ack + "\"" : ""));
  return Bottle::from_text(text);
}

void OutputConnection::write(const Bottle& b, const std::optional<std::string>& envelope) {
  if (carrier_is_text(carrier_)) {
    send_text_command(envelope ? "D " + *envelope : "D", &b);
    if (carrier_ == Carrier::text_ack) {
      auto ack = socket_.read_line(4096);
      if (!ack) throw ConnectionClosed(target_ + " closed before acknowledging");
    }
    return;
  }
  write_message(Message::data(b.encode(version_), envelope, false));
}

Bottle OutputConnection::rpc(const Bottle& request, const std::optional<std::string>& envelope) {
  if (carrier_ == Carrier::text) throw NetworkError("the text carrier has no replies; use text_ack for " + target_);
  if (carrier_ == Carrier::text_ack) {
    send_text_command(envelope ? "d " + *envelope : "d", &request);
    return read_text_reply();
  }
  socket_.write_all(encode_message(Message::data(request.encode(version_), envelope, true)));
  // Carrier::reply: the reply's own bytes, no index; then the ack on tcp.
  Bottle reply = Bottle::read_from(socket_, version_);
  if (carrier_ == Carrier::tcp) read_ack(socket_);
  return reply;
}

Bottle OutputConnection::admin(const Bottle& command) {
  if (carrier_ == Carrier::text_ack) {
    send_text_command("a", &command);
    return read_text_reply();
  }
  if (carrier_is_text(carrier_)) throw NetworkError("admin commands need replies; use text_ack or tcp");
  Message m;
  m.command = PortCommand::simple('a');
  m.payload = command.encode(version_);
  socket_.write_all(encode_message(m));
  Bottle reply = Bottle::read_from(socket_, version_);
  if (carrier_ == Carrier::tcp) read_ack(socket_);
  return reply;
}

void OutputConnection::close() {
  if (!socket_.is_open()) return;
  try {
    // Output units say goodbye with 'q' (as a CH=0 string, like YARP 3.7.2 does).
    if (carrier_is_text(carrier_)) {
      socket_.write_all("q\r\n");
    } else {
      Message q;
      q.command = PortCommand::with_text("q");
      socket_.set_timeout(Millis(500));
      socket_.write_all(encode_message(q));
      if (carrier_ == Carrier::tcp) read_ack(socket_);
    }
  } catch (...) {
    // The peer may already be gone; closing is all that is left.
  }
  socket_.close();
}

// ---------------------------------------------------------------- StreamReader

StreamReader StreamReader::open(const Contact& source, const std::string& reader_name, ConnectOptions o) {
  if (o.carrier != Carrier::tcp && o.carrier != Carrier::fast_tcp)
    throw NetworkError("a reverse reader needs tcp or fast_tcp");
  Socket s = Socket::connect(source.host, source.port, o.timeout);
  s.write_all(encode_handshake(o.carrier, reader_name));
  read_yarp_int(s, "handshake reply");
  Message r;
  r.command = PortCommand::simple('r');  // payload 00 00 00 00 7E 72 00 01
  s.write_all(encode_message(r));
  if (o.carrier == Carrier::tcp) read_ack(s);  // the input unit acks the 'r' as it ends that read
  return StreamReader(std::move(s), o.carrier, o.version);
}

StreamReader StreamReader::open(NameClient& names, const std::string& port_name, const std::string& reader_name,
                                ConnectOptions o) {
  auto c = names.query(port_name);
  if (!c) throw NetworkError("port " + port_name + " is not registered with the name server");
  return open(*c, reader_name, o);
}

std::optional<Message> StreamReader::read(Millis t) {
  socket_.set_timeout(t);
  for (;;) {
    Message m;
    try {
      m = read_message(socket_);
    } catch (const ConnectionClosed&) {
      return std::nullopt;
    }
    if (carrier_ == Carrier::tcp) {
      try {
        socket_.write_all(encode_ack());
      } catch (const ConnectionClosed&) {
        // The source hung up after sending: this message still counts, the next read sees the EOF.
      }
    }
    if (m.command.key == 'q') {
      goodbye_ = true;
      return std::nullopt;
    }
    if (m.command.key == 'D' || m.command.key == 'd') {
      version_.observe(m.payload);
      return m;
    }
    // Other port commands on a data stream carry nothing for us.
  }
}

// ---------------------------------------------------------------- Port

Port::Port(std::string name, NameClient* names, Options options)
    : name_(std::move(name)), names_(names), options_(std::move(options)) {
  listener_ = Listener::bind(options_.host, options_.port);
  if (names_) {
    names_->register_port(name_, "tcp", options_.host == "0.0.0.0" ? "..." : options_.host, listener_.port());
    registered_ = true;
  }
  thread_ = std::thread([this] { serve(); });
}

Port::~Port() { close(); }

void Port::close() {
  if (stopping_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(conn_mutex_);
    for (const auto& [s, at] : active_) s->shutdown();
  }
  connections_.join_all();
  std::vector<Output> outputs;
  {
    std::lock_guard lock(outputs_mutex_);
    outputs.swap(outputs_);
  }
  outputs.clear();  // each says 'q', outside the lock
  listener_.close();
  if (registered_) {
    try {
      names_->unregister(name_);
    } catch (const std::exception&) {
      // The name server may be gone already.
    }
  }
}

void Port::serve() {
  serve_tid_ = static_cast<int>(::gettid());
  connections_.serve(
      listener_, stopping_, conn_mutex_, [this](Socket s) { handle(std::move(s)); }, options_.max_connections,
      [this] { return make_room(); });
}

bool Port::drop_input_locked(const std::string& sender) {
  const auto it = std::find_if(inputs_.begin(), inputs_.end(), [&](const Input& i) { return i.sender == sender; });
  if (it == inputs_.end()) return false;
  inputs_.erase(it);
  return true;
}

void Port::touch(Socket* s) {
  std::lock_guard lock(conn_mutex_);
  if (const auto it = active_.find(s); it != active_.end()) it->second = std::chrono::steady_clock::now();
}

// Under conn_mutex_: closes the connection silent the longest, if it has been silent for idle_eviction.
bool Port::make_room() {
  Socket* idlest = nullptr;
  auto since = std::chrono::steady_clock::now() - options_.idle_eviction;
  for (const auto& [socket, at] : active_)
    if (at <= since) {
      since = at;
      idlest = socket;
    }
  if (!idlest) return false;
  idlest->shutdown();                                  // its thread sees EOF, ends, and takes it out of active_
  active_[idlest] = std::chrono::steady_clock::now();  // not picked again meanwhile
  ++evicted_;
  return true;
}

void Port::handle(Socket s) {
  {
    std::lock_guard lock(conn_mutex_);
    if (stopping_) return;
    active_[&s] = std::chrono::steady_clock::now();
  }
  std::string sender;
  bool goodbye = false;
  try {
    s.set_timeout(options_.timeout);
    const Handshake h = read_handshake(s);
    sender = h.sender;
    {
      std::lock_guard lock(conn_mutex_);
      inputs_.push_back({sender, h.carrier});
    }
    s.write_all(handshake_reply(h.carrier, h.sender, listener_.port()));
    if (h.carrier == Carrier::tcp || h.carrier == Carrier::fast_tcp) {
      goodbye = handle_binary(s, h);
    } else if (carrier_is_text(h.carrier)) {
      goodbye = handle_text(s, h);
    }
  } catch (const std::exception&) {
    // A broken or hostile peer loses its own connection; the port stays up.
  }
  bool was_input = false;
  {
    std::lock_guard lock(conn_mutex_);
    active_.erase(&s);
    was_input = drop_input_locked(sender);
  }
  // A reverse reader became an output and is no input any more; every other input says how it ended.
  if (was_input && options_.on_input_closed && !stopping_) {
    try {
      options_.on_input_closed(sender, goodbye);
    } catch (const std::exception&) {
      // The owner's bookkeeping must not end the connection thread.
    }
  }
}

bool Port::handle_binary(Socket& s, const Handshake& h) {
  const bool acks = h.carrier == Carrier::tcp;
  VersionGuess version(options_.version);
  for (;;) {
    // Wait in short steps so close() is prompt; a silent connection may stay open indefinitely.
    while (!s.wait_readable(Millis(100)))
      if (stopping_) return false;
    Message m;
    try {
      m = read_message(s);
    } catch (const ConnectionClosed&) {
      return false;
    }
    touch(&s);
    const char key = m.command.key;
    if (key == 'D' || key == 'd' || key == 'a') version.observe(m.payload);
    if (key == 'D' || key == 'd') {
      Received r{std::move(m), h.sender, h.carrier, version.version()};
      if (key == 'd') {
        const Bottle reply = reply_for(r);
        s.write_all(reply.encode(version.version()));
      }
      deliver(std::move(r));
    } else if (key == 'a') {
      Bottle reply;
      try {
        reply = admin(Bottle::decode(m.payload, version.version()));
      } catch (const ProtocolError& e) {
        reply = Bottle{-1, std::string("malformed admin message: ") + e.what() + "\r\n"};
      }
      s.write_all(reply.encode(version.version()));
    } else if (key == 'r') {
      // The peer wants to read from us: this connection becomes one of our outputs, if there is room.
      {
        std::lock_guard lock(outputs_mutex_);
        if (outputs_.size() >= options_.max_outputs) return false;
      }
      if (acks) s.write_all(encode_ack());
      {
        std::lock_guard lock(conn_mutex_);
        active_.erase(&s);
        drop_input_locked(h.sender);
      }
      add_output(h.sender, OutputConnection::adopt(std::move(s), h.carrier, h.sender, version.version()));
      return false;
    }
    if (acks) s.write_all(encode_ack());
    if (key == 'q') return true;
  }
}

bool Port::handle_text(Socket& s, const Handshake& h) {
  const bool acks = h.carrier == Carrier::text_ack;
  for (;;) {
    while (!s.wait_readable(Millis(100)))
      if (stopping_) return false;
    auto line = s.read_line(kMaxTextMessageBytes);
    if (!line) return false;
    touch(&s);
    if (line->empty()) continue;
    const char key = (*line)[0];
    const bool data = (key == 'd' || key == 'D') && (line->size() == 1 || (*line)[1] == ' ');
    if (data) {
      const Bottle b = read_text_bottle(s);
      Message m =
          Message::data(b.encode(options_.version),
                        line->size() > 2 ? std::optional<std::string>(line->substr(2)) : std::nullopt, key == 'd');
      Received r{std::move(m), h.sender, h.carrier, options_.version};
      if (key == 'd' && acks) s.write_all(reply_for(r).to_text() + "\r\n");
      deliver(std::move(r));
    } else if (*line == "a") {
      Bottle reply;
      try {
        reply = admin(read_text_bottle(s));
      } catch (const ProtocolError& e) {
        reply = Bottle{-1, std::string("malformed admin message: ") + e.what() + "\r\n"};
      }
      s.write_all(reply.to_text() + "\r\n");
    } else if (*line == "q") {
      return true;
    } else if (key == '*') {
      std::string text;
      for (const auto& l : describe()) text += l + "\r\n";
      s.write_all(text);
    } else if (key == '?' || key == 'h') {
      s.write_all(kPortCommandHelp);
    } else {
      s.write_all("Port command not understood.\r\nType d to send data to the port's owner.\r\nType ? for help.\r\n");
    }
    if (acks) s.write_all("<ACK>\r\n");
  }
}

Bottle Port::reply_for(const Received& r) {
  Replier replier;
  {
    std::lock_guard lock(replier_mutex_);
    replier = replier_;
  }
  if (!replier) return {};
  try {
    return replier(r.bottle(), r);
  } catch (const std::exception& e) {
    return Bottle{-1, std::string("request failed: ") + e.what()};
  }
}

void Port::set_replier(Replier r) {
  std::lock_guard lock(replier_mutex_);
  replier_ = std::move(r);
}

void Port::deliver(Received r) {
  {
    std::lock_guard lock(queue_mutex_);
    queue_size_ += r.message.payload.size();
    queue_.push_back(std::move(r));
    // Nobody reading: the oldest go, so that what is held stays within both limits.
    while (queue_.size() > options_.queue_limit || (queue_size_ > options_.queue_bytes && queue_.size() > 1)) {
      queue_size_ -= queue_.front().message.payload.size();
      queue_.pop_front();
    }
  }
  queue_cv_.notify_all();
}

std::optional<Received> Port::read(Millis t) {
  std::unique_lock lock(queue_mutex_);
  if (!queue_cv_.wait_for(lock, t, [&] { return !queue_.empty(); })) return std::nullopt;
  Received r = std::move(queue_.front());
  queue_.pop_front();
  queue_size_ -= r.message.payload.size();
  return r;
}

class Port::Sender {
 public:
  Sender(OutputConnection c, YarpVersion v, std::size_t depth, std::atomic<std::uint64_t>& dropped, Millis patience)
      : connection_(std::move(c)), version_(v), depth_(std::max<std::size_t>(depth, 1)), dropped_(dropped) {
    // A reader that stops for a while (a `yarp read` under SIGSTOP, a busy viewer) keeps its connection: this
    // thread waits on it for up to `patience` while the others go on, as YARP keeps such a connection.
    connection_.socket().set_timeout(patience);
    thread_ = std::thread([this] { run(); });
  }
  // Sends what is queued no more; the connection then says goodbye ('q') as it closes, which tells the reader that
  // the connection was removed rather than broken.
  ~Sender() {
    {
      std::unique_lock lock(mutex_);
      stop_ = true;
      cv_.notify_all();
      // A write waiting on a stopped reader is cut short (it would otherwise wait out `patience`); that reader
      // then sees no goodbye, as it could not have read one.
      if (!cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return finished_; })) {
        lock.unlock();
        connection_.socket().shutdown();
      }
    }
    thread_.join();
  }
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;

  // False once sending has failed: the reader went away.
  bool push(std::shared_ptr<const Message> m) {
    {
      std::lock_guard lock(mutex_);
      if (failed_) return false;
      queue_.push_back(std::move(m));
      while (queue_.size() > depth_) {
        queue_.pop_front();
        ++dropped_;
      }
    }
    cv_.notify_one();
    return true;
  }

 private:
  void run() {
    send_queued();
    {
      std::lock_guard lock(mutex_);
      finished_ = true;
    }
    cv_.notify_all();
  }
  void send_queued() {
    for (;;) {
      std::shared_ptr<const Message> m;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        m = std::move(queue_.front());
        queue_.pop_front();
      }
      try {
        if (carrier_is_text(connection_.carrier()))
          connection_.write(Bottle::decode(m->payload, version_), m->envelope());
        else
          connection_.write_message(*m);
      } catch (const std::exception&) {
        std::lock_guard lock(mutex_);
        failed_ = true;
        queue_.clear();
        return;
      }
    }
  }

  OutputConnection connection_;
  YarpVersion version_;
  std::size_t depth_;
  std::atomic<std::uint64_t>& dropped_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<const Message>> queue_;
  bool stop_ = false, failed_ = false, finished_ = false;
  std::thread thread_;
};

// Under outputs_mutex_: the outputs to `target`, taken out of outputs_ (one, as YARP keeps one route per target),
// for the caller to close after the lock, since closing waits on the network.
std::vector<Port::Output> Port::take_outputs_locked(const std::string& target) {
  std::vector<Output> taken;
  for (auto it = outputs_.begin(); it != outputs_.end();) {
    if (it->target == target) {
      taken.push_back(std::move(*it));
      it = outputs_.erase(it);
    } else {
      ++it;
    }
  }
  return taken;
}

void Port::add_output(std::string target, OutputConnection c) {
  const Carrier carrier = c.carrier();
  auto sender = std::make_shared<Sender>(std::move(c), options_.version, options_.output_queue, dropped_,
                                         options_.output_patience);
  std::vector<Output> replaced;  // closed after the lock
  {
    std::lock_guard lock(outputs_mutex_);
    // One connection per target, as YARP replaces an existing route.
    replaced = take_outputs_locked(target);
    outputs_.push_back(Output{std::move(target), carrier, std::move(sender)});
  }
  outputs_cv_.notify_all();
}

std::size_t Port::write_message(const Message& m) {
  const auto shared = std::make_shared<const Message>(m);
  std::vector<Output> failed;  // closed after the lock
  std::size_t ok = 0;
  {
    std::lock_guard lock(outputs_mutex_);
    for (auto it = outputs_.begin(); it != outputs_.end();) {
      if (it->sender->push(shared)) {
        ++ok;
        ++it;
      } else {
        failed.push_back(std::move(*it));  // the reader went away
        it = outputs_.erase(it);
      }
    }
  }
  return ok;
}

std::size_t Port::write(const Bottle& b, const std::optional<std::string>& envelope) {
  return write_message(Message::data(b.encode(options_.version), envelope, false));
}

void Port::connect_to(const std::string& target, Carrier carrier) {
  if (!names_) throw NetworkError("port " + name_ + " has no name server to find " + target);
  ConnectOptions o{carrier, options_.version, options_.timeout};
  add_output(target, OutputConnection::open(*names_, target, name_, o));
}

bool Port::disconnect_from(const std::string& target) {
  std::vector<Output> gone;  // closed after the lock
  {
    std::lock_guard lock(outputs_mutex_);
    gone = take_outputs_locked(target);
  }
  return !gone.empty();
}

std::vector<std::string> Port::outputs() const {
  std::lock_guard lock(outputs_mutex_);
  std::vector<std::string> out;
  for (const auto& o : outputs_) out.push_back(o.target);
  return out;
}

std::vector<std::string> Port::inputs() const {
  std::lock_guard lock(conn_mutex_);
  std::vector<std::string> names;
  for (const Input& i : inputs_) names.push_back(i.sender);
  return names;
}

std::vector<std::string> Port::describe() const {
  // The wording of PortCore::describe in YARP 3.7, line by line.
  std::vector<std::string> lines{"This is " + name_ + " at tcp://" + options_.host + ":" +
                                 std::to_string(listener_.port()) + "/"};
  {
    std::lock_guard lock(outputs_mutex_);
    for (const auto& o : outputs_)
      lines.push_back("There is an output connection from " + name_ + " to " + o.target + " using " +
                      carrier_name(o.carrier));
    if (outputs_.empty()) lines.emplace_back("There are no outgoing connections");
  }
  std::lock_guard lock(conn_mutex_);
  for (const Input& i : inputs_)
    lines.push_back("There is an input connection from " + i.sender + " to " + name_ + " using " +
                    carrier_name(i.carrier));
  if (inputs_.empty()) lines.emplace_back("There are no incoming connections");
  return lines;
}

bool Port::wait_for_outputs(std::size_t n, Millis t) const {
  std::unique_lock lock(outputs_mutex_);
  return outputs_cv_.wait_for(lock, t, [&] { return outputs_.size() >= n; });
}

Bottle Port::admin(const Bottle& cmd) {
  // PortCore::adminBlock, the part `yarp connect`/`yarp disconnect` use. Replies as YARP 3.7.2 words them.
  if (cmd.empty()) return Bottle{-1, "empty admin command\r\n"};
  const std::string op = vocab_text(cmd[0].as_vocab_lenient());
  auto text_arg = [&](std::size_t i) -> std::string {
    if (i >= cmd.size()) return {};
    return cmd[i].is_string() ? cmd[i].as_string() : cmd[i].to_text();
  };
  // What `yarp exists`/`yarp ping` and `yarp admin rpc` ask first: the admin protocol's version, as PortCore
  // words it ([ver] 1 2 3, distinct from the library's version), and the list of commands.
  if (op == "ver") return Bottle{vocab("ver"), 1, 2, 3};
  if (op == "help")
    return Bottle{vocab("many"),
                  "[help]                  # give this help",
                  "[ver]                   # report protocol version information",
                  "[add] $portname         # add an output connection",
                  "[add] $portname $car    # add an output with a given protocol",
                  "[del] $portname         # remove an input or output connection",
                  "[list] [in]             # list input connections",
                  "[list] [out]            # list output connections",
                  "[list] [in]  $portname  # give details for input",
                  "[list] [out] $portname  # give details for output",
                  "[prop] get              # get all user-defined port properties",
                  "[prop] get $prop        # get a user-defined port property (prop, val)",
                  "[prop] set $prop $val   # set a user-defined port property (prop, val)",
                  "[prop] get $portname    # get Qos properties of a connection to/from a port",
                  "[prop] get $cur_port    # get information about current process (e.g., scheduling priority, pid)"};
  if (op == "list") {
    const std::string dir = cmd.size() > 1 ? vocab_text(cmd[1].as_vocab_lenient()) : "out";
    const std::string which = text_arg(2);
    Bottle reply;
    const std::vector<std::string> names = dir == "in" ? inputs() : outputs();
    if (which.empty()) {
      for (const auto& n : names) reply.add(n);
      return reply;
    }
    if (dir == "out") {
      std::lock_guard lock(outputs_mutex_);
      for (const auto& o : outputs_)
        if (o.target == which)
          return Bottle{Bottle{"from", name_}, Bottle{"to", o.target}, Bottle{"carrier", carrier_name(o.carrier)}};
    }
    return reply;  // nothing matches: an empty reply
  }
  if (op == "add") {
    const std::string target = text_arg(1);
    try {
      auto [carrier, port] = split_carrier_target(target);
      connect_to(port, carrier.value_or(Carrier::tcp));
      return Bottle{0, "Added connection from " + name_ + " to " + target + "\r\n"};
    } catch (const std::exception& e) {
      return Bottle{-1, "Cannot connect to " + target + ": " + e.what() + "\r\n"};
    }
  }
  if (op == "del") {
    const std::string target = text_arg(1);
    const std::string port = split_carrier_target(target).second;
    if (disconnect_from(port)) return Bottle{0, "Removed connection from " + name_ + " to " + target + "\r\n"};
    return Bottle{-1, "Could not find an outgoing connection to " + target + "\r\n"};
  }
  if (op == "prop") return admin_prop(cmd);
  return Bottle{-1, "Unknown admin command " + op + "\r\n"};
}

Bottle Port::admin_prop(const Bottle& cmd) {
  // PortCore's [prop] [get] and [prop] [set], which yarpmanager and `yarp admin rpc` use: the properties a peer
  // stored, and for the port's own name what the process, the platform and the port are.
  const std::string sub = cmd.size() > 1 ? vocab_text(cmd[1].as_vocab_lenient()) : "";
  const std::string key = cmd.size() > 2 ? (cmd[2].is_string() ? cmd[2].as_string() : cmd[2].to_text()) : "";
  if (sub == "set") {
    if (key.empty() || key.size() > kMaxPropertyBytes || cmd.size() < 4 ||
        Bottle{cmd[3]}.encode().size() > kMaxPropertyBytes)
      return Bottle{vocab("fail")};
    std::lock_guard lock(properties_mutex_);
    if (!properties_.count(key) && properties_.size() >= kMaxProperties) return Bottle{vocab("fail")};
    properties_[key] = cmd[3];
    return Bottle{vocab("ok")};
  }
  if (sub != "get") return Bottle{-1, "Unknown admin command prop " + sub + "\r\n"};
  // A Property prints as a list of (key value) pairs, sorted by key.
  const auto dict = [](std::map<std::string, Value> m) {
    Bottle b;
    for (auto& [k, v] : m) b.add(Bottle{k, std::move(v)});
    return b;
  };
  if (key.empty()) {
    std::lock_guard lock(properties_mutex_);
    return dict(properties_);
  }
  if (key[0] != '/') {
    std::lock_guard lock(properties_mutex_);
    const auto it = properties_.find(key);
    return it == properties_.end() ? Bottle{} : Bottle{it->second};
  }
  const Bottle sched{"sched", dict({{"policy", 0}, {"priority", 0}, {"tid", serve_tid_.load()}})};
  if (key == name_) {
    return Bottle{sched,
                  Bottle{"process", dict({{"arguments", process_arguments()},
                                          {"name", process_name()},
                                          {"pid", static_cast<int>(::getpid())},
                                          {"policy", 0},
                                          {"priority", 0}})},
                  Bottle{"platform", dict({{"hostname", options_.host}, {"os", "Linux"}})},
                  Bottle{"port", dict({{"is_input", 1}, {"is_output", 1}, {"is_rpc", 0}, {"type", ""}})}};
  }
  const auto ins = inputs(), outs = outputs();
  if (std::find(ins.begin(), ins.end(), key) != ins.end() || std::find(outs.begin(), outs.end(), key) != outs.end())
    return Bottle{sched, Bottle{"qos", dict({{"tos", 0}})}};
  return Bottle{vocab("fail"), "cannot find any connection to/from " + key};
}

}  // namespace cgpip::yarp
