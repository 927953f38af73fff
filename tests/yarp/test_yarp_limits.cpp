// What a YARP peer can make cgpip hold: every length, count and total has a bound, checked against real
// sockets on loopback where a socket is what the peer controls.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"

using namespace cgpip::yarp;

namespace {

// A stream with no known length, as a socket is, that hands out `prefix` and then zeros forever, counting
// what it gave.
class EndlessSource final : public ByteSource {
 public:
  explicit EndlessSource(std::string prefix) : prefix_(std::move(prefix)) {}
  void read(void* out, std::size_t n, const char*) override {
    auto* p = static_cast<char*>(out);
    for (std::size_t i = 0; i < n; ++i, ++given) p[i] = given < prefix_.size() ? prefix_[given] : '\0';
  }
  std::size_t given = 0;

 private:
  std::string prefix_;
};

}  // namespace

TEST_CASE("an rpc reply read from a stream is bounded: a claimed length is refused before it is read",
          "[yarp][limits]") {
  // A Bottle of one string that claims 512 MiB: before, the reader allocated it and read on for as long as
  // the peer kept sending.
  std::string reply;
  put_int32(reply, tag::list);
  put_int32(reply, 1);
  put_int32(reply, tag::string);
  put_int32(reply, 512 << 20);
  EndlessSource lie(reply);
  CHECK_THROWS_AS(Bottle::read_from(lie), ProtocolError);
  CHECK(lie.given <= Bottle::kMaxStreamBytes);
  // And a list claiming millions of items is refused at its count.
  std::string many;
  put_int32(many, tag::list);
  put_int32(many, 1 << 23);
  EndlessSource count(many);
  CHECK_THROWS_WITH(Bottle::read_from(count), Catch::Contains("bytes left"));
  CHECK(count.given <= 64);
  // A real reply within the bound still reads.
  EndlessSource fine(Bottle{"ok", 1, 2.5}.encode());
  CHECK(Bottle::read_from(fine) == Bottle{"ok", 1, 2.5});
}

TEST_CASE("a text-carrier message that never ends is cut at 1 MiB, and the port goes on", "[yarp][limits]") {
  // A patient port: it would wait 30 s for the rest of a message, so a prompt close is the limit's doing.
  Port::Options o;
  o.timeout = Millis(30000);
  Port in("/test/limits/text", nullptr, o);
  Socket s = Socket::connect("127.0.0.1", in.contact().port);
  s.set_timeout(Millis(10000));
  s.write_all(encode_handshake(Carrier::text, "/x"));
  s.write_all("d\r\n(");
  const std::string line(64 << 10, 'a');
  bool closed = false;
  try {
    for (int i = 0; i < 64; ++i) s.write_all(line + "\r\n");  // 4 MiB inside one open bracket
  } catch (const NetworkError&) {
    closed = true;  // the port closed the connection while we wrote: what it should do
  }
  if (!closed) {
    // Whatever the port said (its welcome), it then closes on its own, without waiting for the rest: EOF,
    // not a read that times out.
    s.set_timeout(Millis(3000));
    char c;
    bool eof = false;
    try {
      for (int i = 0; i < 4096; ++i) s.read(&c, 1, "reply");
    } catch (const TimeoutError&) {
    } catch (const ConnectionClosed&) {
      eof = true;
    }
    CHECK(eof);
  }
  CHECK_FALSE(in.read(Millis(200)));
  OutputConnection ok = OutputConnection::open(in.contact(), "/test/good", {Carrier::text});
  ok.write(Bottle{"still", "here"});
  const auto r = in.read(Millis(3000));
  REQUIRE(r);
  CHECK(r->bottle() == Bottle{"still", "here"});
}

TEST_CASE("messages that nobody reads are bounded in bytes as well as in number", "[yarp][limits]") {
  Port::Options o;
  o.queue_bytes = 1 << 20;
  Port in("/test/limits/queue", nullptr, o);
  OutputConnection out = OutputConnection::open(in.contact(), "/test/writer", {Carrier::tcp});
  const std::string blob(300 << 10, 'x');
  for (int i = 0; i < 10; ++i) out.write(Bottle{i, blob});
  std::size_t n = 0, bytes = 0;
  int last = -1;
  while (const auto r = in.read(Millis(500))) {
    ++n;
    bytes += r->message.payload.size();
    last = r->bottle()[0].as_int32();
  }
  // Before, all ten (3 MiB) waited; now the oldest went, and the newest is there.
  CHECK(n <= 4);
  CHECK(bytes <= (1 << 20) + (310 << 10));
  CHECK(last == 9);
}

TEST_CASE("connections are bounded: at the limit the longest idle one makes room, or the new one is closed",
          "[yarp][limits]") {
  Port::Options o;
  o.max_connections = 3;
  o.idle_eviction = Millis(3000);  // far longer than opening three connections takes, even on a loaded machine
  Port in("/test/limits/conns", nullptr, o);
  std::vector<OutputConnection> idle;
  for (int i = 0; i < 3; ++i)
    idle.push_back(OutputConnection::open(in.contact(), "/test/idle" + std::to_string(i), {Carrier::tcp}));
  // Straight away, none has been idle long enough: the fourth is closed unanswered.
  CHECK_THROWS(OutputConnection::open(in.contact(), "/test/early", {Carrier::tcp, YarpVersion::v3, Millis(1000)}));
  CHECK(in.connections_refused() == 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(3500));
  // Later, the idlest makes room, and the new one is served.
  OutputConnection fresh = OutputConnection::open(in.contact(), "/test/fresh", {Carrier::tcp});
  fresh.write(Bottle{"in"});
  const auto r = in.read(Millis(3000));
  REQUIRE(r);
  CHECK(r->sender == "/test/fresh");
  CHECK(in.connections_evicted() == 1);
}

TEST_CASE("a reader that stops reading delays only its own messages: the others get theirs at once",
          "[yarp][limits][outputs]") {
  NameServer server;
  NameClient names(server.address());
  Port source("/test/limits/source", &names);
  Port fast("/test/limits/fast", &names);
  source.connect_to("/test/limits/fast");
  // A reverse reader that asks for the stream and then reads nothing, as a `yarp read` stopped by SIGSTOP.
  Socket stalled = Socket::connect("127.0.0.1", source.contact().port);
  stalled.write_all(encode_handshake(Carrier::tcp, "/test/limits/stalled"));
  Message r;
  r.command = PortCommand::simple('r');
  stalled.write_all(encode_message(r));
  REQUIRE(source.wait_for_outputs(2, Millis(3000)));

  const std::string frame(512 << 10, 'f');  // 40 of these fill any socket buffer many times over
  int received = 0;
  // Each frame waits for the reading port to have it: with the stalled reader beside it, before, the writer
  // waited on that one for the socket timeout.
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 40; ++i) {
    CHECK(source.write(Bottle{i, frame}) == 2);
    if (fast.read(Millis(3000))) ++received;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Reported, not asserted (the machine is shared): the reading port's rate beside the stopped one, which reads 0.
  WARN("stopped-reader test: the reading port got " << received << " frames of 512 KiB in " << seconds << " s ("
                                                    << received / seconds << " per second); the stopped one 0");
  // Every message reached the reader that reads; the stopped one's queue dropped its oldest instead of holding
  // up the writer, and it is still connected.
  CHECK(received == 40);
  CHECK(source.messages_dropped() > 0);
  const std::vector<std::string> outputs = source.outputs();
  CHECK(std::find(outputs.begin(), outputs.end(), "/test/limits/stalled") != outputs.end());
  // The stopped reader resumes: it reads what its connection held, then the newest frames, on the same
  // connection (before, the writer gave up on it after the socket timeout and dropped it for good).
  std::this_thread::sleep_for(std::chrono::milliseconds(6000));  // longer than the port's 5 s socket timeout
  for (int i = 40; i < 44; ++i) source.write(Bottle{i, frame});
  stalled.set_timeout(Millis(5000));
  read_yarp_int(stalled, "handshake reply");  // what it never read: the port's reply and the ack of its 'r'
  read_ack(stalled);
  int newest = -1;
  for (int k = 0; k < 60 && newest < 43; ++k) {
    const Message m = read_message(stalled);
    newest = Bottle::decode(m.payload)[0].as_int32();
    stalled.write_all(encode_ack());
  }
  CHECK(newest == 43);
  WARN("stopped-reader test: after 6 s stopped, the stopped reader resumed on its connection and read up to frame "
       << newest);
}
