// Our clients against a peer replaying the real server's bytes (they must send exactly what the real
// client sent), and our servers fed the real client's bytes (they must answer in the same form).
#include <catch2/catch.hpp>

#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/yarp_captures.hpp"

using namespace cgpip::yarp;
using cgpip::test::fixture;
using cgpip::test::form;
using cgpip::test::raw_exchange;
using cgpip::test::ReplayPeer;

TEST_CASE("name client sends the real client's bytes (fixtures nameserver/*)", "[yarp][fixture][nameserver]") {
  {
    ReplayPeer peer(fixture("nameserver/register_explicit.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    const Contact c = names.register_port("/cap/foo", "tcp", "127.0.0.1", 12345);
    CHECK(c == Contact{"/cap/foo", "127.0.0.1", 12345, "tcp"});
    CHECK(peer.captured() == fixture("nameserver/register_explicit.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/register_auto.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    const Contact c = names.register_port("/cap/r", "...", "127.0.0.1", -1);
    CHECK(c.port == 10002);
    CHECK(peer.captured() == fixture("nameserver/register_auto.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/set_offers.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    const auto values = names.set("/cap/r", "offers",
                                  {"http", "name_ser", "local", "tcp", "fast_tcp", "mcast", "udp", "text", "text_ack",
                                   "bayer", "portmonitor", "priority", "rossrv", "tcpros", "unix_stream", "xmlrpc"});
    CHECK(values.size() == 16);
    CHECK(values.front() == "bayer");
    CHECK(peer.captured() == fixture("nameserver/set_offers.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/announce.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    CHECK(names.announce("/cap/r"));  // "[ok]" ends the reply; there is no end line
    CHECK(peer.captured() == fixture("nameserver/announce.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/query_known.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    CHECK(names.query("/cap/foo") == Contact{"/cap/foo", "127.0.0.1", 12345, "tcp"});
    CHECK(peer.captured() == fixture("nameserver/query_known.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/query_unknown.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    CHECK_FALSE(names.query("/cap/r"));
    CHECK(peer.captured() == fixture("nameserver/query_unknown.c2s.bin"));
  }
  {
    ReplayPeer peer(fixture("nameserver/unregister.s2c.bin"));
    NameClient names("127.0.0.1", peer.port());
    names.unregister("/cap/foo");
    CHECK(peer.captured() == fixture("nameserver/unregister.c2s.bin"));
  }
}

TEST_CASE("the name-server peer answers like yarpserver (fixtures nameserver/*)", "[yarp][fixture][nameserver]") {
  NameServer server;
  // In the order they were captured: the explicit registration first.
  CHECK(raw_exchange(server.port(), fixture("nameserver/query_unknown.c2s.bin")) ==
        fixture("nameserver/query_unknown.s2c.bin"));
  CHECK(raw_exchange(server.port(), fixture("nameserver/register_explicit.c2s.bin")) ==
        fixture("nameserver/register_explicit.s2c.bin"));
  CHECK(raw_exchange(server.port(), fixture("nameserver/query_known.c2s.bin")) ==
        fixture("nameserver/query_known.s2c.bin"));
  const std::string auto_reply = raw_exchange(server.port(), fixture("nameserver/register_auto.c2s.bin"));
  CHECK(form(auto_reply) == form(fixture("nameserver/register_auto.s2c.bin")));
  CHECK(auto_reply.find("port " + std::to_string(server.port() + 2) + " ") != std::string::npos);
  CHECK(raw_exchange(server.port(), fixture("nameserver/set_offers.c2s.bin")) ==
        fixture("nameserver/set_offers.s2c.bin"));
  CHECK(raw_exchange(server.port(), fixture("nameserver/announce.c2s.bin")) == fixture("nameserver/announce.s2c.bin"));
  CHECK(raw_exchange(server.port(), fixture("nameserver/unregister.c2s.bin")) ==
        fixture("nameserver/unregister.s2c.bin"));
  CHECK(raw_exchange(server.port(), fixture("nameserver/query_known.c2s.bin")) ==
        fixture("nameserver/query_unknown.s2c.bin"));
}

TEST_CASE("output connections send the real sender's bytes (fixtures data/*)", "[yarp][fixture][data]") {
  SECTION("yarp write: two bottles over tcp, then q") {
    ReplayPeer peer(fixture("data/bottles_tcp.s2c.bin"));
    {
      OutputConnection out = OutputConnection::open({"/cap/r", "127.0.0.1", peer.port()}, "/cap/w");
      out.write(Bottle::from_text("hello 42 3.5"));
      out.write(Bottle::from_text("(1 2 3) [vocb] \"a string\" -7"));
    }  // closing says q
    CHECK(peer.captured() == fixture("data/bottles_tcp.c2s.bin"));
  }
  SECTION("yarp rpc: a request, the reply, then q") {
    ReplayPeer peer(fixture("data/rpc_reply_tcp.s2c.bin"));
    {
      OutputConnection out = OutputConnection::open({"/cap/srv", "127.0.0.1", peer.port()}, "anon_rpc");
      CHECK(out.rpc(Bottle::from_text("get cup1 0.1")).to_text() == "reply 1 2.5 ok");
    }
    CHECK(peer.captured() == fixture("data/rpc_reply_tcp.c2s.bin"));
  }
  SECTION("the grabber: two frames with envelopes, over tcp and fast_tcp") {
    for (auto [file, carrier] : {std::pair{"data/image_tcp_2frames", Carrier::tcp},
                                 std::pair{"data/image_fast_tcp_2frames", Carrier::fast_tcp}}) {
      const std::string c2s = fixture(std::string(file) + ".c2s.bin");
      // The frames, from the fixture itself.
      MemorySource in(c2s);
      read_handshake(in);
      const Message f1 = read_message(in), f2 = read_message(in);
      ReplayPeer peer(fixture(std::string(file) + ".s2c.bin"));
      {
        OutputConnection out =
            OutputConnection::open({"/cap/img", "127.0.0.1", peer.port()}, "/cap/grabber", {carrier});
        for (const Message* f : {&f1, &f2}) out.write_message(image_message(decode_image(f->payload), f->envelope()));
      }
      const std::string sent = peer.captured();
      CHECK(sent.substr(0, c2s.size()) == c2s);  // then our 'q', which the capture did not include
    }
  }
  SECTION("yarp connect: admin blocks over text_ack") {
    struct Case {
      const char* file;
      Bottle command;
      const char* reply;
    };
    const Case cases[] = {
        {"admin/list_out_empty", Bottle{vocab("list"), vocab("out"), "/cap/r"}, ""},
        {"admin/add_tcp", Bottle{vocab("add"), "tcp://cap/r"},
         "0 \"Added connection from /cap/w to tcp://cap/r\\r\\n\""},
        {"admin/list_out_one", Bottle{vocab("list"), vocab("out"), "/cap/img"},
         "(from \"/cap/grabber\") (to \"/cap/img\") (carrier tcp)"},
        {"admin/del", Bottle{vocab("del"), "/cap/img"}, "0 \"Removed connection from /cap/grabber to /cap/img\\r\\n\""},
        {"admin/add_fast_tcp", Bottle{vocab("add"), "fast_tcp://cap/img"},
         "0 \"Added connection from /cap/grabber to fast_tcp://cap/img\\r\\n\""},
    };
    for (const Case& c : cases) {
      INFO(c.file);
      ReplayPeer peer(fixture(std::string(c.file) + ".s2c.bin"));
      {
        OutputConnection out = OutputConnection::open({"/src", "127.0.0.1", peer.port()}, "admin", {Carrier::text_ack});
        CHECK(out.admin(c.command).to_text() == c.reply);
        out.socket().close();  // yarp connect hangs up without a q
      }
      CHECK(peer.captured() == fixture(std::string(c.file) + ".c2s.bin"));
    }
  }
}

TEST_CASE("our Port answers the real clients' bytes in the same form", "[yarp][fixture][port]") {
  NameServer server;
  NameClient names(server.address());

  SECTION("bottles from yarp write: handshake reply and one ack per message") {
    Port r("/cap/r", &names);
    const std::string want = fixture("data/bottles_tcp.s2c.bin");
    const std::string got = raw_exchange(r.contact().port, fixture("data/bottles_tcp.c2s.bin"), want.size());
    CHECK(got == yarp_int(r.contact().port) + encode_ack() + encode_ack() + encode_ack());
    CHECK(got.size() == want.size());
    auto m1 = r.read(Millis(2000));
    auto m2 = r.read(Millis(2000));
    REQUIRE(m1);
    REQUIRE(m2);
    CHECK(m1->sender == "/cap/w");
    CHECK(m1->bottle().to_text() == "hello 42 3.5");  // what `yarp read` printed
    CHECK(m2->bottle().to_text() == "(1 2 3) [vocb] \"a string\" -7");
  }
  SECTION("a request from yarp rpc: the reply bytes, then the acks") {
    Port srv("/cap/srv", &names);
    srv.set_replier([](const Bottle& req, const Received&) {
      CHECK(req.to_text() == "get cup1 0.1");
      return Bottle::from_text("reply 1 2.5 ok");
    });
    const std::string want = fixture("data/rpc_reply_tcp.s2c.bin");
    const std::string got = raw_exchange(srv.contact().port, fixture("data/rpc_reply_tcp.c2s.bin"), want.size());
    CHECK(got.substr(8) == want.substr(8));
    CHECK(parse_yarp_int(got.substr(0, 8), "port") == srv.contact().port);
  }
  SECTION("frames from the grabber, tcp and fast_tcp") {
    Port img("/cap/img", &names);
    for (const char* file : {"data/image_tcp_2frames", "data/image_fast_tcp_2frames"}) {
      const std::string want = fixture(std::string(file) + ".s2c.bin");
      const std::string got = raw_exchange(img.contact().port, fixture(std::string(file) + ".c2s.bin"), want.size());
      CHECK(parse_yarp_int(got.substr(0, 8), "port") == img.contact().port);  // YarpInt(our port), then the acks
      CHECK(got.substr(8) == want.substr(8));
      for (int i = 0; i < 2; ++i) {
        auto m = img.read(Millis(2000));
        REQUIRE(m);
        REQUIRE(m->envelope());
        CHECK(Stamp::parse(*m->envelope()));
        CHECK(m->image().size() == cv::Size(320, 240));
      }
    }
  }
  SECTION("admin blocks from yarp connect, to a source port") {
    Port dst_r("/cap/r", &names);
    Port dst_img("/cap/img", &names);
    {
      Port w("/cap/w", &names);
      CHECK(raw_exchange(w.contact().port, fixture("admin/list_out_empty.c2s.bin")) ==
            fixture("admin/list_out_empty.s2c.bin"));
      CHECK(raw_exchange(w.contact().port, fixture("admin/add_tcp.c2s.bin")) == fixture("admin/add_tcp.s2c.bin"));
      CHECK(w.outputs() == std::vector<std::string>{"/cap/r"});
    }
    Port grabber("/cap/grabber", &names);
    grabber.connect_to("/cap/img");
    CHECK(raw_exchange(grabber.contact().port, fixture("admin/list_out_one.c2s.bin")) ==
          fixture("admin/list_out_one.s2c.bin"));
    CHECK(raw_exchange(grabber.contact().port, fixture("admin/del.c2s.bin")) == fixture("admin/del.s2c.bin"));
    CHECK(grabber.outputs().empty());
    CHECK(raw_exchange(grabber.contact().port, fixture("admin/add_fast_tcp.c2s.bin")) ==
          fixture("admin/add_fast_tcp.s2c.bin"));
    CHECK(grabber.outputs() == std::vector<std::string>{"/cap/img"});
  }
}
