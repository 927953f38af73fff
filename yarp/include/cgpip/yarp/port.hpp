#pragma once
// YARP port connections over the tcp, fast_tcp, text and text_ack carriers (ROBOT-INTERFACES.md 1b, 1c, 1f):
//   - OutputConnection: we connect to a remote port and send it Bottles or images ('D', acked on tcp),
//     or make RPC calls ('d': the reply's raw bytes come back without an index, then the ack; on
//     text_ack the reply is a text line, then "<ACK>").
//   - StreamReader: we connect to a streaming port (a camera) and send 'r', so the connection turns
//     round and the port streams its frames, envelopes included, to us (recipe ii).
//   - Port: a named port that listens, registers with the name server and accepts connections:
//     incoming data (tcp, fast_tcp, text, text_ack), RPC requests, reverse ('r') readers, and the admin
//     commands `yarp connect`/`yarp disconnect` send to a *source* port ([list] [out] "/dst",
//     [add] "tcp://dst", [del] "/dst"), so that `yarp connect /ours /theirs` works. On the text carriers it
//     also answers the port commands `yarp ping` and a person at `telnet` use: `*` (describe) and `?`.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "cgpip/yarp/bottle.hpp"
#include "cgpip/yarp/image_header.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/socket.hpp"
#include "cgpip/yarp/wire.hpp"

namespace cgpip::yarp {

struct ConnectOptions {
  Carrier carrier = Carrier::tcp;
  YarpVersion version = YarpVersion::v3;  // float tags of binary Bottles
  Millis timeout{5000};
};

// An image as one message: header and pixels in two blocks, as yarp::sig::Image writes them.
Message image_message(const cv::Mat& image, std::optional<std::string> envelope = std::nullopt,
                      int quantum = kDefaultQuantum);

class OutputConnection {
 public:
  // Connects to target (host, port) and performs the handshake; `sender` is our port name (or a name
  // without '/' for a connection that belongs to no port).
  static OutputConnection open(const Contact& target, const std::string& sender, ConnectOptions options = {});
  static OutputConnection open(NameClient& names, const std::string& port_name, const std::string& sender,
                               ConnectOptions options = {});
  // Takes over an accepted socket whose peer asked for a reverse connection ('r').
  static OutputConnection adopt(Socket socket, Carrier carrier, std::string target, YarpVersion version);

  OutputConnection(OutputConnection&&) noexcept = default;
  OutputConnection& operator=(OutputConnection&&) noexcept = default;
  ~OutputConnection();

  // 'D' data, with an optional envelope (e.g. Stamp::text()); waits for the ack on tcp/text_ack.
  void write(const Bottle& b, const std::optional<std::string>& envelope = std::nullopt);
  // Any message (binary carriers only); acked on tcp.
  void write_message(const Message& m);
  // 'd' request and its reply.
  Bottle rpc(const Bottle& request, const std::optional<std::string>& envelope = std::nullopt);
  // 'a' admin command and its reply.
  Bottle admin(const Bottle& command);
  // Sends 'q' (best effort) and closes.
  void close();

  bool is_open() const { return socket_.is_open(); }
  Carrier carrier() const { return carrier_; }
  const std::string& target() const { return target_; }
  Socket& socket() { return socket_; }

 private:
  OutputConnection(Socket s, Carrier c, std::string target, YarpVersion v)
      : socket_(std::move(s)), carrier_(c), target_(std::move(target)), version_(v) {}
  void send_text_command(const std::string& command_line, const Bottle* body);
  Bottle read_text_reply();
  Socket socket_;
  Carrier carrier_;
  std::string target_;
  YarpVersion version_;
};

// Reads a streaming port by connecting to it and reversing the connection (recipe ii).
class StreamReader {
 public:
  // `reader_name` without '/' (ROBOT-INTERFACES.md 1b) for a connection that belongs to no port of ours, or the
  // name of our port that the source should list the connection under (so `yarp disconnect` can name it).
  static StreamReader open(const Contact& source, const std::string& reader_name = "cgpip_reader",
                           ConnectOptions options = {Carrier::fast_tcp, YarpVersion::v3, Millis(5000)});
  static StreamReader open(NameClient& names, const std::string& port_name,
                           const std::string& reader_name = "cgpip_reader",
                           ConnectOptions options = {Carrier::fast_tcp, YarpVersion::v3, Millis(5000)});
  // The next data message ('D'/'d'; on tcp it is acked); nullopt once the source closes ('q' or EOF).
  // TimeoutError if nothing arrives within t; ProtocolError on a malformed frame.
  std::optional<Message> read(Millis t);
  void close() { socket_.close(); }
  Carrier carrier() const { return carrier_; }
  // The source's YARP version, for decoding the Bottles it streams: the option it was opened with until its
  // messages tell (VersionGuess).
  YarpVersion version() const { return version_.version(); }
  // After read() returned nullopt: whether the source said goodbye ('q': it removed the connection or closed its
  // port) rather than breaking off.
  bool said_goodbye() const { return goodbye_; }

 private:
  StreamReader(Socket s, Carrier c, YarpVersion v) : socket_(std::move(s)), carrier_(c), version_(v) {}
  Socket socket_;
  Carrier carrier_;
  VersionGuess version_;
  bool goodbye_ = false;
};

// What a Port received.
struct Received {
  Message message;  // command (with envelope) and payload; for text carriers the payload is the Bottle's binary form
  std::string sender;
  Carrier carrier = Carrier::tcp;
  // The sender's YARP version as far as its connection has told it (VersionGuess), else the port's option.
  YarpVersion version = YarpVersion::v3;
  std::optional<std::string> envelope() const { return message.envelope(); }
  Bottle bottle() const { return Bottle::decode(message.payload, version); }
  Bottle bottle(YarpVersion v) const { return Bottle::decode(message.payload, v); }
  cv::Mat image(ImageHeader* header = nullptr) const;
};

class Port {
 public:
  struct Options {
    std::string host = "127.0.0.1";  // where we listen and what we register
    int port = 0;                    // 0: any free port
    // The version of binary Bottles on a connection until the peer's bytes tell it (VersionGuess), and of what
    // the port sends on its outputs.
    YarpVersion version = YarpVersion::v3;
    Millis timeout{5000};
    std::size_t queue_limit = 64;                     // oldest received messages are dropped beyond this
    std::size_t queue_bytes = std::size_t{64} << 20;  // ... or beyond this many bytes of them in all
    // Connections at once. A new one beyond them closes the one idle the longest, if it has been idle for
    // idle_eviction; otherwise the new one is closed at once.
    std::size_t max_connections = 64;
    Millis idle_eviction{5000};
    std::size_t output_queue = 4;   // messages waiting per output connection; beyond, the oldest is dropped
    std::size_t max_outputs = 64;   // output connections; a reverse reader ('r') beyond them is closed
    Millis output_patience{60000};  // how long an output's sender waits on a reader that stopped reading
    // Called (on the connection's thread) when an input connection ends: with true when its sender said goodbye
    // ('q', as a source does when `yarp disconnect` removes the connection or its port closes), false when it
    // broke off (a crash, a cut network, a malformed stream).
    std::function<void(const std::string& sender, bool said_goodbye)> on_input_closed;
  };
  // Connections refused or closed to make room, since the port opened.
  std::uint64_t connections_refused() const { return connections_.refused(); }
  std::uint64_t connections_evicted() const { return evicted_; }
  // Input connections being served right now (reverse readers, once they are outputs, are not among them).
  std::size_t open_connections() const {
    std::lock_guard lock(conn_mutex_);
    return active_.size();
  }
  // Messages an output's queue dropped because its reader was slower than the writer.
  std::uint64_t messages_dropped() const { return dropped_; }
  using Replier = std::function<Bottle(const Bottle& request, const Received& message)>;

  // Listens, then registers `name` with `names` (if given) as tcp host:port.
  Port(std::string name, NameClient* names, Options options);
  Port(std::string name, NameClient* names) : Port(std::move(name), names, Options{}) {}
  ~Port();
  Port(const Port&) = delete;
  Port& operator=(const Port&) = delete;

  const std::string& name() const { return name_; }
  Contact contact() const { return {name_, options_.host, listener_.port(), "tcp"}; }

  // Incoming data, oldest first; nullopt after t without any.
  std::optional<Received> read(Millis t);
  // Answers 'd' requests (RPC); without one the reply is an empty Bottle.
  void set_replier(Replier r);

  // To every output connection (made by connect_to, by an admin [add], or by a reverse reader): queued for
  // each output's sender, so it returns without waiting on any reader. An output whose sending failed is
  // dropped. Returns how many outputs took the message.
  std::size_t write(const Bottle& b, const std::optional<std::string>& envelope = std::nullopt);
  std::size_t write_message(const Message& m);

  // What an admin [add] "carrier://name" does: query the name server and connect out.
  void connect_to(const std::string& target, Carrier carrier = Carrier::tcp);
  bool disconnect_from(const std::string& target);
  std::vector<std::string> outputs() const;
  std::vector<std::string> inputs() const;
  bool wait_for_outputs(std::size_t n, Millis t) const;

  // The admin reply for one admin Bottle, as the connection handlers use it.
  Bottle admin(const Bottle& command);
  // What the port command `*` answers on a text carrier (PortCore::describe): "This is NAME at tcp://HOST:PORT/",
  // then one line per output and per input connection, or a line saying there are none.
  std::vector<std::string> describe() const;
  // Properties that admin [prop] [set] stored and [prop] [get] reads; at most this many keys, each value at most
  // kMaxPropertyBytes encoded (an admin message may be far larger), so a peer can store 256 KiB in all.
  static constexpr std::size_t kMaxProperties = 64;
  static constexpr std::size_t kMaxPropertyBytes = 4096;
  void close();

 private:
  // One output connection with its own sender thread and a short queue that drops its oldest message when a
  // new one comes (a YARP port's setStrict(false)): a slow or stopped reader delays its own messages only,
  // and no lock of the port is held while a message goes over the network.
  class Sender;
  struct Output {
    std::string target;
    Carrier carrier;
    std::shared_ptr<Sender> sender;
  };
  void serve();
  void handle(Socket s);
  // Each serves one connection until it ends: true when the peer said goodbye ('q').
  bool handle_binary(Socket& s, const Handshake& h);
  bool handle_text(Socket& s, const Handshake& h);
  void deliver(Received r);
  Bottle reply_for(const Received& r);
  void add_output(std::string target, OutputConnection c);
  Bottle admin_prop(const Bottle& cmd);

  std::string name_;
  NameClient* names_;
  Options options_;
  Listener listener_;
  bool registered_ = false;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  std::atomic<int> serve_tid_{0};  // the listening thread, which [prop] [get] reports as the port's

  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Received> queue_;
  std::size_t queue_size_ = 0;  // payload bytes in queue_
  std::mutex replier_mutex_;
  Replier replier_;

  mutable std::mutex outputs_mutex_;
  mutable std::condition_variable outputs_cv_;
  std::vector<Output> outputs_;

  mutable std::mutex conn_mutex_;
  ConnectionThreads connections_;
  // Every input connection being served, with when it last spoke.
  std::map<Socket*, std::chrono::steady_clock::time_point> active_;
  struct Input {
    std::string sender;
    Carrier carrier;
  };
  std::vector<Input> inputs_;
  std::mutex properties_mutex_;
  std::map<std::string, Value> properties_;
  std::atomic<std::uint64_t> evicted_{0};
  std::atomic<std::uint64_t> dropped_{0};
  void touch(Socket* s);
  // Under conn_mutex_: forgets one input connection of `sender`; false when there was none.
  bool drop_input_locked(const std::string& sender);
  std::vector<Output> take_outputs_locked(const std::string& target);
  bool make_room();
};

// Splits "tcp://cap/r" into (tcp, "/cap/r"); a plain "/cap/r" has no carrier.
std::pair<std::optional<Carrier>, std::string> split_carrier_target(const std::string& target);

}  // namespace cgpip::yarp
