#include "cgpip/yarp/socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace cgpip::yarp {

namespace {
std::string errno_text() { return std::strerror(errno); }

std::string address_text(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

sockaddr_in resolve(const std::string& host, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const std::string h = host.empty() ? "0.0.0.0" : host;
  if (inet_pton(AF_INET, h.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(h.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) throw NetworkError("cannot resolve " + h + ":" + std::to_string(port) + ": " + gai_strerror(rc));
  a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return a;
}

int poll_one(int fd, short events, Millis t) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int rc = ::poll(&p, 1, static_cast<int>(t.count()));
    if (rc < 0 && errno == EINTR) continue;
    return rc;
  }
}
}  // namespace

Socket::Socket(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}
Socket::Socket(Socket&& o) noexcept
    : fd_(o.fd_), peer_(std::move(o.peer_)), buf_(std::move(o.buf_)), pos_(o.pos_), timeout_(o.timeout_) {
  o.fd_ = -1;
}
Socket& Socket::operator=(Socket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    peer_ = std::move(o.peer_);
    buf_ = std::move(o.buf_);
    pos_ = o.pos_;
    timeout_ = o.timeout_;
    o.fd_ = -1;
  }
  return *this;
}
Socket::~Socket() { close(); }

Socket Socket::connect(const std::string& host, int port, Millis timeout) {
  const std::string where = host + ":" + std::to_string(port);
  const sockaddr_in a = resolve(host, port);
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError("cannot create a socket for " + where + ": " + errno_text());
  Socket s(fd, where);
  // Non-blocking connect, so the timeout holds even when the host drops SYNs.
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) throw NetworkError("cannot connect to " + where + ": " + errno_text());
    const int rc = poll_one(fd, POLLOUT, timeout);
    if (rc == 0) throw TimeoutError("timed out connecting to " + where);
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (rc < 0 || err != 0) throw NetworkError("cannot connect to " + where + ": " + std::strerror(err ? err : errno));
  }
  fcntl(fd, F_SETFL, flags);
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // small acks and commands must not wait
  s.set_timeout(timeout);
  return s;
}

void Socket::write_all(std::string_view bytes) {
  if (fd_ < 0) throw NetworkError("write to closed connection " + peer_);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (poll_one(fd_, POLLOUT, timeout_) == 0) throw TimeoutError("timed out writing to " + peer_);
      continue;
    }
    if (n < 0 && (errno == EPIPE || errno == ECONNRESET)) throw ConnectionClosed("connection to " + peer_ + " closed");
    throw NetworkError("cannot write to " + peer_ + ": " + errno_text());
  }
}

std::size_t Socket::fill(const char* what) {
  if (fd_ < 0) throw NetworkError(std::string("read from closed connection ") + peer_);
  if (pos_ == buf_.size()) {
    buf_.clear();
    pos_ = 0;
  }
  const int rc = poll_one(fd_, POLLIN, timeout_);
  if (rc == 0)
    throw TimeoutError("timed out after " + std::to_string(timeout_.count()) + " ms reading " + what + " from " +
                       peer_);
  if (rc < 0) throw NetworkError("cannot read from " + peer_ + ": " + errno_text());
  char tmp[65536];
  for (;;) {
    const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n > 0) {
      buf_.append(tmp, static_cast<std::size_t>(n));
      return static_cast<std::size_t>(n);
    }
    if (n == 0) return 0;
    if (errno == EINTR) continue;
    if (errno == ECONNRESET) return 0;
    throw NetworkError("cannot read from " + peer_ + ": " + errno_text());
  }
}

void Socket::read(void* out, std::size_t n, const char* what) {
  char* dst = static_cast<char*>(out);
  std::size_t got = 0;
  while (got < n) {
    if (pos_ < buf_.size()) {
      const std::size_t take = std::min(n - got, buf_.size() - pos_);
      std::memcpy(dst + got, buf_.data() + pos_, take);
      pos_ += take;
      got += take;
      continue;
    }
    // Large reads (image rows) go straight into the destination once the buffer is drained.
    if (n - got >= 65536) {
      const int rc = poll_one(fd_, POLLIN, timeout_);
      if (rc == 0)
        throw TimeoutError("timed out after " + std::to_string(timeout_.count()) + " ms reading " + what + " from " +
                           peer_);
      const ssize_t r = ::recv(fd_, dst + got, n - got, 0);
      if (r > 0) {
        got += static_cast<std::size_t>(r);
        continue;
      }
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 && errno != ECONNRESET) throw NetworkError("cannot read from " + peer_ + ": " + errno_text());
      throw ConnectionClosed(std::string("connection from ") + peer_ + " closed while reading " + what);
    }
    if (fill(what) == 0)
      throw ConnectionClosed(std::string("connection from ") + peer_ + " closed while reading " + what);
  }
}

std::optional<std::string> Socket::read_line(std::size_t max) {
  std::string line;
  for (;;) {
    if (pos_ == buf_.size() && fill("a line") == 0) {
      if (line.empty()) return std::nullopt;
      throw ConnectionClosed("connection from " + peer_ + " closed in the middle of a line");
    }
    const std::size_t nl = buf_.find('\n', pos_);
    const std::size_t end = nl == std::string::npos ? buf_.size() : nl;
    line.append(buf_, pos_, end - pos_);
    pos_ = nl == std::string::npos ? buf_.size() : nl + 1;
    if (line.size() > max) throw ProtocolError("line from " + peer_ + " longer than " + std::to_string(max) + " bytes");
    if (nl != std::string::npos) break;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

bool Socket::wait_readable(Millis t) {
  if (pos_ < buf_.size()) return true;
  if (fd_ < 0) return false;
  return poll_one(fd_, POLLIN, t) > 0;
}

void Socket::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

void Socket::shutdown_write() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

void Socket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string Socket::peer_host() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return {};
  char buf[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return buf;
}

std::string Socket::local_host() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return {};
  char buf[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return buf;
}

int Socket::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

Listener Listener::bind(const std::string& host, int port) {
  const std::string where = (host.empty() ? "0.0.0.0" : host) + ":" + std::to_string(port);
  const sockaddr_in a = resolve(host, port);
  Listener l;
  l.fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (l.fd_ < 0) throw NetworkError("cannot create a socket for " + where + ": " + errno_text());
  const int one = 1;
  setsockopt(l.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(l.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw NetworkError("cannot listen on " + where + ": " + errno_text());
  if (::listen(l.fd_, 16) != 0) throw NetworkError("cannot listen on " + where + ": " + errno_text());
  sockaddr_in got{};
  socklen_t len = sizeof got;
  getsockname(l.fd_, reinterpret_cast<sockaddr*>(&got), &len);
  l.port_ = ntohs(got.sin_port);
  l.host_ = host.empty() ? "0.0.0.0" : host;
  return l;
}

Listener::Listener(Listener&& o) noexcept : fd_(o.fd_), port_(o.port_), host_(std::move(o.host_)) { o.fd_ = -1; }
Listener& Listener::operator=(Listener&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    port_ = o.port_;
    host_ = std::move(o.host_);
    o.fd_ = -1;
  }
  return *this;
}
Listener::~Listener() { close(); }

std::optional<Socket> Listener::accept(Millis t) {
  if (fd_ < 0) return std::nullopt;
  const int rc = poll_one(fd_, POLLIN, t);
  if (rc <= 0) return std::nullopt;
  sockaddr_in a{};
  socklen_t len = sizeof a;
  const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&a), &len, SOCK_CLOEXEC);
  if (fd < 0) return std::nullopt;
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return Socket(fd, address_text(a));
}

void Listener::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void ConnectionThreads::serve(Listener& listener, const std::atomic<bool>& stopping, std::mutex& mutex,
                              const std::function<void(Socket)>& handle, std::size_t max,
                              const std::function<bool()>& make_room) {
  while (!stopping) {
    auto s = listener.accept(Millis(50));
    std::lock_guard lock(mutex);
    for (auto it = entries_.begin(); it != entries_.end();) {
      if (*it->done) {
        it->thread.join();
        it = entries_.erase(it);
      } else {
        ++it;
      }
    }
    if (!s) continue;
    // A connection closed to make room ends its thread soon after; until then there is one more.
    if (entries_.size() >= max && !(make_room && make_room())) {
      ++refused_;
      continue;  // `s` closes here
    }
    auto done = std::make_shared<std::atomic<bool>>(false);
    entries_.push_back({std::thread([handle, done, sock = std::move(*s)]() mutable {
                          handle(std::move(sock));
                          *done = true;
                        }),
                        done});
  }
}

void ConnectionThreads::join_all() {
  for (Entry& e : entries_)
    if (e.thread.joinable()) e.thread.join();
  entries_.clear();
}

}  // namespace cgpip::yarp
