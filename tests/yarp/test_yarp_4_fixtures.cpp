// The real YARP 4.0.0 traffic of tests/data/yarp-4.0.0 (captured from the v4.0.0 tag's yarpserver, yarp and
// yarpdev; its README lists what differs from 3.7.2): decoded and re-encoded byte for byte under 4.0's tags,
// answered by our peers as the real ones answered, and told apart from 3.7.2 traffic by its bytes alone.
#include <catch2/catch.hpp>

#include <sstream>

#include "cgpip/yarp/image_header.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "cgpip/yarp/wire.hpp"
#include "support/yarp_captures.hpp"

using namespace cgpip::yarp;
using cgpip::test::form;
using cgpip::test::raw_exchange;
using cgpip::test::ReplayPeer;

namespace {
const std::string kV4 = "yarp-4.0.0";
std::string v4(const std::string& name) { return cgpip::test::fixture(name, kV4); }
std::string v3(const std::string& name) { return cgpip::test::fixture(name); }
Message q_message() {
  Message q;
  q.command = PortCommand::with_text("q");
  return q;
}
// The carriers a fixture's `set NAME offers ...` line names, in the order the client sent them.
std::vector<std::string> offered(const std::string& c2s) {
  std::istringstream in(c2s);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  REQUIRE(words.size() > 4);
  return {words.begin() + 4, words.end()};
}
}  // namespace

TEST_CASE("YARP 4.0.0 bottles from yarp write: 4.0's float tag, re-encoded byte for byte", "[yarp][fixture][v4]") {
  const std::string c2s = v4("data/bottles_tcp.c2s.bin");
  MemorySource in(c2s);
  const Handshake h = read_handshake(in);
  CHECK(h.carrier == Carrier::tcp);
  CHECK(h.sender == "/cap/w");
  const Message m1 = read_message(in), m2 = read_message(in), m3 = read_message(in);
  CHECK(in.remaining() == 0);
  CHECK(m3.command.key == 'q');
  // 3.5 travels under FLOAT64 20: 3.x has no such tag, so only 4.0 reads the first message.
  CHECK(version_evidence(m1.payload) == YarpVersion::v4);
  CHECK(Bottle::decode(m1.payload, YarpVersion::v4).to_text() == "hello 42 3.5");
  CHECK_THROWS_AS(Bottle::decode(m1.payload, YarpVersion::v3), ProtocolError);
  // The second has no float: both read it alike, so it tells nothing.
  CHECK_FALSE(version_evidence(m2.payload));
  CHECK(Bottle::decode(m2.payload, YarpVersion::v4).to_text() == "(1 2 3) [vocb] \"a string\" -7");

  std::string ours = encode_handshake(Carrier::tcp, "/cap/w");
  for (const char* line : {"hello 42 3.5", "(1 2 3) [vocb] \"a string\" -7"})
    ours += encode_message(Message::data(Bottle::from_text(line).encode(YarpVersion::v4)));
  CHECK(ours + encode_message(q_message()) == c2s);
  // The 3.7.2 capture of the same lines differs in that one tag byte (README, difference 1).
  const std::string old = v3("data/bottles_tcp.c2s.bin");
  REQUIRE(old.size() == c2s.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < c2s.size(); ++i) differ += old[i] != c2s[i];
  CHECK(differ == 1);
  CHECK(static_cast<unsigned char>(c2s[0x56]) == 0x14);
  CHECK(static_cast<unsigned char>(old[0x56]) == 0x0a);

  const std::string s2c = v4("data/bottles_tcp.s2c.bin");
  MemorySource back(s2c);
  const int port = read_yarp_int(back, "port");
  CHECK(s2c == yarp_int(port) + encode_ack() + encode_ack() + encode_ack());
}

TEST_CASE("YARP 4.0.0 yarp rpc to yarp rpcserver: request and reply under 4.0's tags", "[yarp][fixture][v4]") {
  const std::string c2s = v4("data/rpc_reply_tcp.c2s.bin");
  MemorySource in(c2s);
  const Handshake h = read_handshake(in);
  CHECK(h.sender == "anon_rpc");
  const Message m = read_message(in);
  CHECK(m.command.key == 'd');
  CHECK(version_evidence(m.payload) == YarpVersion::v4);
  CHECK(Bottle::decode(m.payload, YarpVersion::v4) == Bottle::from_text("get cup1 0.1"));
  CHECK(
      encode_handshake(Carrier::tcp, "anon_rpc") +
          encode_message(Message::data(Bottle::from_text("get cup1 0.1").encode(YarpVersion::v4), std::nullopt, true)) +
          encode_message(q_message()) ==
      c2s);
  const std::string s2c = v4("data/rpc_reply_tcp.s2c.bin");
  MemorySource back(s2c);
  const int port = read_yarp_int(back, "port");
  CHECK(Bottle::read_from(back, YarpVersion::v4).to_text() == "reply 1 2.5 ok");
  CHECK(s2c ==
        yarp_int(port) + Bottle::from_text("reply 1 2.5 ok").encode(YarpVersion::v4) + encode_ack() + encode_ack());
}

TEST_CASE("YARP 4.0.0 frames from yarpdev: the 60-byte header as 3.7.2's, re-encoded byte for byte",
          "[yarp][fixture][v4][image]") {
  struct Stream {
    const char* file;
    Carrier carrier;
    int first_seq;  // 4.0.0 counts only the frames it sends (README, difference 4)
  };
  for (const Stream& st : {Stream{"data/image_tcp_2frames", Carrier::tcp, 0},
                           Stream{"data/image_fast_tcp_2frames", Carrier::fast_tcp, 16}}) {
    INFO(st.file);
    const std::string c2s = v4(std::string(st.file) + ".c2s.bin");
    MemorySource in(c2s);
    const Handshake h = read_handshake(in);
    CHECK(h.carrier == st.carrier);
    CHECK(h.sender == "/cap/grabber");
    std::string ours = encode_handshake(st.carrier, "/cap/grabber");
    for (int i = 0; i < 2; ++i) {
      const Message m = read_message(in);
      REQUIRE(m.envelope());
      const auto stamp = Stamp::parse(*m.envelope());
      REQUIRE(stamp);
      CHECK(stamp->seq == st.first_seq + i);
      CHECK(stamp->text() == *m.envelope());
      ImageHeader header;
      const cv::Mat img = decode_image(m.payload, &header);
      CHECK(header == ImageHeader::make(pixel::rgb, 320, 240));  // quantum 8, top row first: as 3.7.2 sends it
      CHECK(m.payload.substr(0, kImageHeaderBytes) == header.encode());
      // One red row on black (README): a row of R=255 that the grabber moves down a row per frame.
      cv::Mat red;
      cv::extractChannel(img, red, 2);
      CHECK(cv::countNonZero(red) == 320);
      ours += encode_message(image_message(img, stamp->text()));
    }
    CHECK(in.remaining() == 0);
    CHECK(ours == c2s);
  }
}

TEST_CASE("YARP 4.0.0 admin blocks are 3.7.2's byte for byte, so the 3.7.2 admin tests cover 4.0",
          "[yarp][fixture][v4][admin]") {
  for (const char* f :
       {"admin/list_out_empty", "admin/add_tcp", "admin/list_out_one", "admin/del", "admin/add_fast_tcp"})
    for (const char* dir : {".c2s.bin", ".s2c.bin"}) {
      INFO(f << dir);
      CHECK(v4(std::string(f) + dir) == v3(std::string(f) + dir));
    }
}

TEST_CASE("the name-server peer answers YARP 4.0.0's clients as yarpserver 4.0.0 did",
          "[yarp][fixture][v4][nameserver]") {
  NameServer server;
  CHECK(raw_exchange(server.port(), v4("nameserver/query_unknown.c2s.bin")) == v4("nameserver/query_unknown.s2c.bin"));
  CHECK(raw_exchange(server.port(), v4("nameserver/register_explicit.c2s.bin")) ==
        v4("nameserver/register_explicit.s2c.bin"));
  CHECK(raw_exchange(server.port(), v4("nameserver/query_known.c2s.bin")) == v4("nameserver/query_known.s2c.bin"));
  CHECK(form(raw_exchange(server.port(), v4("nameserver/register_auto.c2s.bin"))) ==
        form(v4("nameserver/register_auto.s2c.bin")));
  // 4.0's carrier list (shmem in, the ROS carriers out), answered sorted as the real server did.
  CHECK(raw_exchange(server.port(), v4("nameserver/set_offers.c2s.bin")) == v4("nameserver/set_offers.s2c.bin"));
  CHECK(raw_exchange(server.port(), v4("nameserver/announce.c2s.bin")) == v4("nameserver/announce.s2c.bin"));
  CHECK(raw_exchange(server.port(), v4("nameserver/unregister.c2s.bin")) == v4("nameserver/unregister.s2c.bin"));

  // And our name client sends 4.0.0's client bytes.
  ReplayPeer peer(v4("nameserver/set_offers.s2c.bin"));
  NameClient names("127.0.0.1", peer.port());
  const auto carriers = offered(v4("nameserver/set_offers.c2s.bin"));
  CHECK(names.set("/cap/r", "offers", carriers).size() == carriers.size());
  CHECK(peer.captured() == v4("nameserver/set_offers.c2s.bin"));
}

TEST_CASE("connections set to YARP 4 send the 4.0.0 sender's bytes", "[yarp][fixture][v4][data]") {
  {
    ReplayPeer peer(v4("data/bottles_tcp.s2c.bin"));
    {
      OutputConnection out =
          OutputConnection::open({"/cap/r", "127.0.0.1", peer.port()}, "/cap/w", {Carrier::tcp, YarpVersion::v4});
      out.write(Bottle::from_text("hello 42 3.5"));
      out.write(Bottle::from_text("(1 2 3) [vocb] \"a string\" -7"));
    }
    CHECK(peer.captured() == v4("data/bottles_tcp.c2s.bin"));
  }
  ReplayPeer peer(v4("data/rpc_reply_tcp.s2c.bin"));
  {
    OutputConnection out =
        OutputConnection::open({"/cap/srv", "127.0.0.1", peer.port()}, "anon_rpc", {Carrier::tcp, YarpVersion::v4});
    CHECK(out.rpc(Bottle::from_text("get cup1 0.1")).to_text() == "reply 1 2.5 ok");
  }
  CHECK(peer.captured() == v4("data/rpc_reply_tcp.c2s.bin"));
}

TEST_CASE("a port set for YARP 3 serves 3.7.2 and 4.0.0 peers at once: each connection's bytes tell its version",
          "[yarp][fixture][v4][port]") {
  NameServer server;
  NameClient names(server.address());
  SECTION("bottles") {
    Port r("/cap/r", &names);  // Options::version is v3
    for (const std::string& set : {std::string("yarp-3.7.2"), kV4}) {
      INFO(set);
      const std::string want = cgpip::test::fixture("data/bottles_tcp.s2c.bin", set);
      raw_exchange(r.contact().port, cgpip::test::fixture("data/bottles_tcp.c2s.bin", set), want.size());
      auto m1 = r.read(Millis(2000)), m2 = r.read(Millis(2000));
      REQUIRE(m1);
      REQUIRE(m2);
      CHECK(m1->version == (set == kV4 ? YarpVersion::v4 : YarpVersion::v3));
      CHECK(m1->bottle().to_text() == "hello 42 3.5");  // what `yarp read` printed, for either release
      CHECK(m2->bottle().to_text() == "(1 2 3) [vocb] \"a string\" -7");
    }
  }
  SECTION("rpc: the reply goes back under the tags of the request's release") {
    Port srv("/cap/srv", &names);
    srv.set_replier([](const Bottle& req, const Received&) {
      CHECK(req.to_text() == "get cup1 0.1");
      return Bottle::from_text("reply 1 2.5 ok");
    });
    for (const std::string& set : {kV4, std::string("yarp-3.7.2")}) {
      INFO(set);
      const std::string want = cgpip::test::fixture("data/rpc_reply_tcp.s2c.bin", set);
      const std::string got =
          raw_exchange(srv.contact().port, cgpip::test::fixture("data/rpc_reply_tcp.c2s.bin", set), want.size());
      CHECK(got.substr(8) == want.substr(8));
    }
  }
}

TEST_CASE("version evidence: only bytes that one release alone reads settle a connection", "[yarp][v4]") {
  CHECK_FALSE(version_evidence(Bottle{1, "two", vocab("thr")}.encode()));  // no floats: either
  CHECK(version_evidence(Bottle{2.5}.encode(YarpVersion::v3)) == YarpVersion::v3);
  CHECK(version_evidence(Bottle{2.5}.encode(YarpVersion::v4)) == YarpVersion::v4);
  CHECK(version_evidence(Bottle{2.5f}.encode(YarpVersion::v3)) == YarpVersion::v3);  // FLOAT32 128
  // A list of float64 travels with one common tag: 10 under 3.x, 20 under 4.0.
  const Bottle joints{0.1, -0.2, 0.3, 0.0, 1.5, -2.25};
  CHECK(version_evidence(joints.encode(YarpVersion::v3)) == YarpVersion::v3);
  CHECK(version_evidence(joints.encode(YarpVersion::v4)) == YarpVersion::v4);
  CHECK_FALSE(version_evidence("garbage"));  // neither reads it
  VersionGuess g(YarpVersion::v3);
  g.observe(Bottle{1}.encode());
  CHECK_FALSE(g.settled());
  g.observe(joints.encode(YarpVersion::v4));
  CHECK(g.settled());
  CHECK(g.version() == YarpVersion::v4);
  g.observe(joints.encode(YarpVersion::v3));  // settled for the rest of the connection
  CHECK(g.version() == YarpVersion::v4);
}
