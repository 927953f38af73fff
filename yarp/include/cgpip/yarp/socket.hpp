#pragma once
// A small RAII TCP socket (POSIX) for the YARP client: connect with a timeout, exact reads with a
// timeout (through a read buffer, so line-oriented text protocols stay cheap), writes that never raise
// SIGPIPE, and a listener. Every error names the peer as host:port.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cgpip/yarp/bytes.hpp"

namespace cgpip::yarp {

class NetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class TimeoutError : public NetworkError {
 public:
  using NetworkError::NetworkError;
};
// The peer closed the connection (EOF), possibly in the middle of a message.
class ConnectionClosed : public NetworkError {
 public:
  using NetworkError::NetworkError;
};

using Millis = std::chrono::milliseconds;

class Socket final : public ByteSource {
 public:
  Socket() = default;
  Socket(int fd, std::string peer);
  Socket(Socket&& o) noexcept;
  Socket& operator=(Socket&& o) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() override;

  static Socket connect(const std::string& host, int port, Millis timeout = Millis(5000));

  // Timeout of each read (and of waiting for a write to make progress).
  void set_timeout(Millis t) { timeout_ = t; }
  Millis timeout() const { return timeout_; }

  void write_all(std::string_view bytes);
  void read(void* out, std::size_t n, const char* what) override;
  // A line without its "\r\n"/"\n"; nullopt on a clean EOF before any byte of it.
  std::optional<std::string> read_line(std::size_t max = 1 << 20);
  // Whether data is ready within t (buffered bytes count).
  bool wait_readable(Millis t);

  // Unblocks a reader in another thread (it sees EOF); the fd stays open until close/destruction.
  void shutdown();
  // Half-close: the peer reads EOF after what was sent, and can still answer.
  void shutdown_write();
  void close();
  bool is_open() const { return fd_ >= 0; }
  const std::string& peer() const { return peer_; }
  std::string peer_host() const;  // the numeric address of the peer
  int local_port() const;
  std::string local_host() const;

 private:
  std::size_t fill(const char* what);  // reads more into buf_; 0 on EOF
  int fd_ = -1;
  std::string peer_;
  std::string buf_;
  std::size_t pos_ = 0;
  Millis timeout_{5000};
};

class Listener {
 public:
  Listener() = default;
  // Binds and listens; port 0 picks a free port. host "" or "0.0.0.0" listens on every interface.
  static Listener bind(const std::string& host, int port);
  Listener(Listener&& o) noexcept;
  Listener& operator=(Listener&& o) noexcept;
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  ~Listener();

  int port() const { return port_; }
  const std::string& host() const { return host_; }
  // A connection, or nullopt when none arrived within t.
  std::optional<Socket> accept(Millis t);
  void close();
  bool is_open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::string host_;
};

// A listener's accept loop with one thread per connection: what the name server and a port both run.
// Finished threads are joined as new connections arrive, so a long-lived server does not pile them up.
class ConnectionThreads {
 public:
  // Accepts until `stopping`; each connection is handed to `handle` on its own thread. `mutex` is the
  // owner's lock over its connection state, held while a thread is started. At `max` connections a new one
  // is closed unaccepted, unless `make_room` (called under `mutex`) closes another for it: threads, sockets
  // and memory stay bounded whatever peers do.
  void serve(Listener& listener, const std::atomic<bool>& stopping, std::mutex& mutex,
             const std::function<void(Socket)>& handle, std::size_t max = 64,
             const std::function<bool()>& make_room = {});
  std::uint64_t refused() const { return refused_; }
  // Joins every connection thread (after the owner shut their sockets down).
  void join_all();

 private:
  struct Entry {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::vector<Entry> entries_;
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace cgpip::yarp
