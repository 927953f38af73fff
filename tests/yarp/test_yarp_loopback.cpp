// Client <-> peer over real loopback TCP: the name server, data with acks, a reverse read of a
// streaming port, a `yarp connect`-style admin add, and RPC over text_ack and tcp.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <future>

#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::yarp;

TEST_CASE("name server: register, query, unregister over TCP", "[yarp][loopback][nameserver]") {
  NameServer server;
  NameClient names(server.address());
  CHECK_FALSE(names.query("/a"));
  const Contact a = names.register_port("/a", "tcp", "127.0.0.1", 23456);
  CHECK(a == Contact{"/a", "127.0.0.1", 23456, "tcp"});
  CHECK(names.query("/a") == a);
  // "..." everywhere: tcp, the client's own address, a port the server picks.
  const Contact b = names.register_port("/b", "...", "...", std::nullopt);
  CHECK(b.carrier == "tcp");
  CHECK(b.host == "127.0.0.1");
  CHECK(b.port >= server.port() + 2);
  const Contact c = names.register_port("/c", "...", "...", -1);
  CHECK(c.port != b.port);
  CHECK(names.set("/a", "offers", {"tcp", "fast_tcp", "tcp"}) == std::vector<std::string>{"fast_tcp", "tcp"});
  CHECK(names.announce("/a"));
  names.unregister("/a");
  CHECK_FALSE(names.query("/a"));
  CHECK(names.query("/b") == b);
  // Re-registration replaces.
  CHECK(names.register_port("/b", "tcp", "127.0.0.1", 23457).port == 23457);
  CHECK(names.query("/b")->port == 23457);
}

TEST_CASE("name server: it is the port /root, and answers Bottles over tcp as yarp clean asks (bot list, gc)",
          "[yarp][loopback][nameserver]") {
  NameServer server;
  NameClient names(server.address());
  // yarpserver registers itself as /root: `yarp name list` shows it and NetworkBase::write("/root", ...) finds it.
  CHECK(names.query("/root") == Contact{"/root", "127.0.0.1", server.port(), "tcp"});
  names.register_port("/cap/live", "tcp", "127.0.0.1", 23456);
  // What `yarp clean` sends: a Bottle to /root over tcp, with a reply expected.
  OutputConnection root = OutputConnection::open(names, "/root", "/yarp/clean", {Carrier::tcp});
  const Bottle list = root.rpc(Bottle{"bot", "list"});
  INFO(list.to_text());
  REQUIRE(list.size() == 3);
  CHECK(list[0].as_string() == "ports");
  CHECK(list[1].to_text() == "(port (name \"/cap/live\") (ip \"127.0.0.1\") (port_number 23456) (carrier tcp))");
  CHECK(list[2].as_list()[1].to_text() == "(name \"/root\")");
  CHECK(root.rpc(Bottle{"bot", "query", "/cap/live"}).to_text() ==
        "port (name \"/cap/live\") (ip \"127.0.0.1\") (port_number 23456) (carrier tcp)");
  CHECK(root.rpc(Bottle{"bot", "query", "/cap/gone"}).to_text() == "port (error -2 \"port not known\")");
  CHECK(root.rpc(Bottle{"gc"}) == Bottle{"garbage collection done."});
  // A legacy command as a Bottle: its text reply, a string per line.
  CHECK(root.rpc(Bottle{"unregister", "/cap/live"}).empty());
  CHECK_FALSE(names.query("/cap/live"));
  CHECK(root.rpc(Bottle{"query", "/root"}) ==
        Bottle{"registration name /root ip 127.0.0.1 port " + std::to_string(server.port()) + " type tcp"});
  // The text protocol has gc too.
  CHECK(names.send("gc").front() == "garbage collection done.");
}

TEST_CASE("name server: what peers may store is bounded", "[yarp][nameserver][limits]") {
  NameServer server;
  const std::size_t existing = 1;  // /root
  for (std::size_t i = existing; i < NameServer::kMaxRegistrations; ++i)
    server.apply(std::string("register /p").append(std::to_string(i)).append(" tcp 127.0.0.1 20000"), "127.0.0.1");
  CHECK(server.apply("register /one/more tcp 127.0.0.1 20000", "127.0.0.1") == "*** end of message\r\n");
  CHECK_FALSE(server.lookup("/one/more"));
  CHECK(server.lookup("/p1"));  // a known name may register again
  CHECK(server.apply("register /p1 tcp 127.0.0.1 20001", "127.0.0.1").find("port 20001") != std::string::npos);
  // Properties: only of registered ports, a bounded number of them and of values.
  CHECK(server.apply("set /nobody offers tcp", "127.0.0.1") == "*** end of message\r\n");
  std::string many = "set /p1 offers";
  for (std::size_t i = 0; i <= NameServer::kMaxPropertyValues; ++i) many += " v" + std::to_string(i);
  CHECK(server.apply(many, "127.0.0.1") == "*** end of message\r\n");
  for (std::size_t i = 0; i < NameServer::kMaxPropertiesPerPort; ++i)
    CHECK(server.apply(std::string("set /p1 k").append(std::to_string(i)).append(" x"), "127.0.0.1").find("= x") !=
          std::string::npos);
  CHECK(server.apply("set /p1 one_more x", "127.0.0.1") == "*** end of message\r\n");
  CHECK(server.apply("set /p1 k0 y", "127.0.0.1").find("= y") != std::string::npos);  // a known one may change
}

TEST_CASE("yarp.conf: lookup order and both file forms", "[yarp][nameserver][config]") {
  CHECK(parse_yarp_conf("10.0.0.2 10000 yarp\n")->host == "10.0.0.2");
  CHECK(parse_yarp_conf("10.0.0.2 10001")->port == 10001);
  CHECK(parse_yarp_conf("10.0.0.2 10001")->mode == "yarp");
  const auto prop = parse_yarp_conf("[name]\nhost 192.168.1.5\nport 10007\n[other]\nhost x\n");
  REQUIRE(prop);
  CHECK(prop->host == "192.168.1.5");
  CHECK(prop->port == 10007);
  CHECK_FALSE(parse_yarp_conf(""));
  CHECK_FALSE(parse_yarp_conf("10.0.0.2 notaport"));

  NameServer server;
  const cgpip::test::TempDir tmp("yarp_conf");
  const auto& dir = tmp.path();
  cgpip::test::write_file(dir / "yarp" / "yarp.conf", "127.0.0.1 " + std::to_string(server.port()) + " yarp\n");
  const char* old_home = std::getenv("YARP_CONFIG_HOME");
  const std::string saved = old_home ? old_home : "";
  ::unsetenv("YARP_CONFIG_HOME");
  ::setenv("XDG_CONFIG_HOME", dir.c_str(), 1);
  CHECK(yarp_config_home() == dir / "yarp");
  NameClient names = NameClient::from_config();
  CHECK(names.port() == server.port());
  names.register_port("/conf", "tcp", "127.0.0.1", 1234);
  CHECK(names.query("/conf"));
  ::setenv("YARP_CONFIG_HOME", (dir / "nowhere").c_str(), 1);  // takes precedence, and has no file
  CHECK_THROWS_WITH(NameClient::from_config(), Catch::Contains("nowhere"));
  ::setenv("YARP_NAMESPACE", "/my-ns", 1);
  CHECK(yarp_conf_path().filename() == "_my_ns.conf");
  ::unsetenv("YARP_NAMESPACE");
  if (old_home) {
    ::setenv("YARP_CONFIG_HOME", saved.c_str(), 1);
  } else {
    ::unsetenv("YARP_CONFIG_HOME");
  }
  ::unsetenv("XDG_CONFIG_HOME");
}

TEST_CASE("an output connection delivers bottles to our input port", "[yarp][loopback][port]") {
  NameServer server;
  NameClient names(server.address());
  Port in("/test/in", &names);
  CHECK(names.query("/test/in") == in.contact());
  for (Carrier carrier : {Carrier::tcp, Carrier::fast_tcp, Carrier::text, Carrier::text_ack}) {
    INFO(carrier_name(carrier));
    OutputConnection out = OutputConnection::open(names, "/test/in", "/test/out", {carrier});
    out.write(Bottle::from_text("hello 42 3.5"));
    out.write(Bottle{"set", "cup1", 0.1, 0.2, 0.3}, Stamp{7, 12.5}.text());
    auto a = in.read(Millis(2000));
    auto b = in.read(Millis(2000));
    REQUIRE(a);
    REQUIRE(b);
    CHECK(a->sender == "/test/out");
    CHECK(a->carrier == carrier);
    CHECK(a->bottle() == Bottle{"hello", 42, 3.5});
    CHECK_FALSE(a->envelope());
    CHECK(b->bottle() == Bottle{"set", "cup1", 0.1, 0.2, 0.3});
    REQUIRE(b->envelope());
    CHECK(Stamp::parse(*b->envelope()) == Stamp{7, 12.5});
  }
  // YARP 4 float tags end to end.
  Port::Options v4;
  v4.version = YarpVersion::v4;
  Port in4("/test/in4", &names, v4);
  OutputConnection out4 = OutputConnection::open(names, "/test/in4", "/test/out", {Carrier::tcp, YarpVersion::v4});
  out4.write(Bottle{2.5});
  auto r4 = in4.read(Millis(2000));
  REQUIRE(r4);
  CHECK(r4->message.payload.substr(0, 4) == std::string("\x14\x01\0\0", 4));
  CHECK(r4->bottle(YarpVersion::v4) == Bottle{2.5});
  in.close();
  CHECK_FALSE(names.query("/test/in"));  // closing unregisters
}

TEST_CASE("a reverse ('r') read of a streaming port", "[yarp][loopback][port][image]") {
  NameServer server;
  NameClient names(server.address());
  Port cam("/test/cam/left", &names);
  cv::Mat frame(48, 64, CV_8UC3);
  cv::randu(frame, 0, 255);
  for (Carrier carrier : {Carrier::fast_tcp, Carrier::tcp}) {
    INFO(carrier_name(carrier));
    StreamReader reader = StreamReader::open(names, "/test/cam/left", "cgpip_reader", {carrier});
    REQUIRE(cam.wait_for_outputs(1, Millis(2000)));
    for (int seq = 0; seq < 3; ++seq) {
      // On tcp the write waits for the reader's ack, so it runs beside the read.
      auto sent = std::async(std::launch::async, [&] {
        return cam.write_message(image_message(frame, Stamp{seq, 100.0 + seq}.text()));
      });
      auto m = reader.read(Millis(2000));
      CHECK(sent.get() == 1);
      REQUIRE(m);
      REQUIRE(m->envelope());
      CHECK(Stamp::parse(*m->envelope()) == Stamp{seq, 100.0 + seq});
      CHECK(cv::norm(decode_image(m->payload), frame, cv::NORM_INF) == 0);
    }
    reader.close();
    // The source notices on its next write and drops the output.
    for (int i = 0; i < 20 && !cam.outputs().empty(); ++i) {
      cam.write_message(image_message(frame));
      std::this_thread::sleep_for(Millis(20));
    }
    CHECK(cam.outputs().empty());
  }
  // The source closing ends the stream cleanly.
  StreamReader reader = StreamReader::open(names, "/test/cam/left");
  REQUIRE(cam.wait_for_outputs(1, Millis(2000)));
  cam.close();
  CHECK_FALSE(reader.read(Millis(2000)));
}

TEST_CASE("yarp connect /ours /theirs: admin add, list and del on our source port", "[yarp][loopback][admin]") {
  NameServer server;
  NameClient names(server.address());
  Port src("/test/src", &names);
  Port dst("/test/dst", &names);
  auto admin = [&](const Bottle& cmd) {
    OutputConnection a = OutputConnection::open(names, "/test/src", "admin", {Carrier::text_ack});
    Bottle reply = a.admin(cmd);
    a.socket().close();
    return reply;
  };
  CHECK(admin(Bottle{vocab("list"), vocab("out"), "/test/dst"}).empty());
  CHECK(admin(Bottle{vocab("add"), "tcp://test/dst"}) ==
        Bottle{0, "Added connection from /test/src to tcp://test/dst\r\n"});
  CHECK(admin(Bottle{vocab("list"), vocab("out"), "/test/dst"}).to_text() ==
        "(from \"/test/src\") (to \"/test/dst\") (carrier tcp)");
  CHECK(admin(Bottle{vocab("list"), vocab("out")}) == Bottle{"/test/dst"});
  CHECK(src.write(Bottle{"via", "connect"}) == 1);
  auto got = dst.read(Millis(2000));
  REQUIRE(got);
  CHECK(got->sender == "/test/src");
  CHECK(got->bottle() == Bottle{"via", "connect"});
  CHECK(admin(Bottle{vocab("del"), "/test/dst"}) == Bottle{0, "Removed connection from /test/src to /test/dst\r\n"});
  CHECK(src.outputs().empty());
  CHECK(admin(Bottle{vocab("add"), "fast_tcp://test/nobody"})[0].as_int32() == -1);
  // The same admin block over a binary tcp connection ('a' command).
  OutputConnection bin = OutputConnection::open(names, "/test/src", "admin", {Carrier::tcp});
  CHECK(bin.admin(Bottle{vocab("add"), "/test/dst"})[0].as_int32() == 0);
  CHECK(src.outputs() == std::vector<std::string>{"/test/dst"});
  // What `yarp exists` and `yarp ping` ask: the admin protocol version, as YARP's PortCore answers it (a vocab
  // and three integers), where before this was "Unknown admin command ver"; and the command list.
  CHECK(bin.admin(Bottle{vocab("ver")}) == Bottle{vocab("ver"), 1, 2, 3});
  CHECK(admin(Bottle{vocab("ver")}).to_text() == "[ver] 1 2 3");
  const Bottle help = admin(Bottle{vocab("help")});
  REQUIRE(help.size() > 3);
  CHECK(help[0].as_vocab() == vocab("many"));
  CHECK(help[1].as_string().rfind("[help]", 0) == 0);
}

namespace {
// What `yarp ping` and a person at telnet do: a text_ack connection, one port command line, then the lines
// of the answer up to "<ACK>".
std::vector<std::string> port_command(const Port& port, const std::string& line) {
  Socket s = Socket::connect("127.0.0.1", port.contact().port, Millis(3000));
  s.set_timeout(Millis(3000));
  s.write_all(encode_handshake(Carrier::text_ack, "/test/pinger") + line + "\r\n");
  std::vector<std::string> got;
  for (;;) {
    auto l = s.read_line();
    REQUIRE(l);
    if (*l == "<ACK>") break;
    if (l->rfind("Welcome", 0) != 0) got.push_back(*l);
  }
  s.write_all("q\r\n");
  return got;
}
}  // namespace

TEST_CASE("yarp ping: describe (*), help (?) and admin prop get, as YARP's PortCore words them",
          "[yarp][loopback][admin]") {
  NameServer server;
  NameClient names(server.address());
  Port src("/test/src", &names);
  Port dst("/test/dst", &names);
  const std::string at = "This is /test/src at tcp://127.0.0.1:" + std::to_string(src.contact().port) + "/";
  // Alone, the describing connection is the one input (YARP lists every input unit, the asking one too).
  CHECK(port_command(src, "*") == std::vector<std::string>{at, "There are no outgoing connections",
                                                           "There is an input connection from /test/pinger to "
                                                           "/test/src using text_ack"});
  src.connect_to("/test/dst", Carrier::fast_tcp);
  OutputConnection feed = OutputConnection::open(names, "/test/src", "/test/feed", {Carrier::tcp});
  feed.write(Bottle{1});
  REQUIRE(src.read(Millis(2000)));
  const auto lines = port_command(src, "*");
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == at);
  CHECK(lines[1] == "There is an output connection from /test/src to /test/dst using fast_tcp");
  // The inputs in the order they came: the feed, then the asking connection.
  CHECK(lines[2] == "There is an input connection from /test/feed to /test/src using tcp");
  CHECK(lines[3] == "There is an input connection from /test/pinger to /test/src using text_ack");
  const auto help = port_command(src, "?");
  REQUIRE(help.size() > 5);
  CHECK(help[0] == "This is a YARP port.  Here are the commands it responds to:");
  CHECK(help[1].rfind("*       Gives a description of this port", 0) == 0);
  CHECK(port_command(src, "x") == std::vector<std::string>{"Port command not understood.",
                                                           "Type d to send data to the port's owner.",
                                                           "Type ? for help."});

  auto admin = [&](const Bottle& cmd) {
    OutputConnection a = OutputConnection::open(names, "/test/src", "admin", {Carrier::text_ack});
    Bottle reply = a.admin(cmd);
    a.socket().close();
    return reply;
  };
  CHECK(admin(Bottle{vocab("prop"), vocab("get")}).empty());
  CHECK(admin(Bottle{vocab("prop"), vocab("set"), "colour", "red"}) == Bottle{vocab("ok")});
  CHECK(admin(Bottle{vocab("prop"), vocab("get"), "colour"}) == Bottle{"red"});
  CHECK(admin(Bottle{vocab("prop"), vocab("get")}).to_text() == "(colour red)");
  // The port's own name: scheduling, process, platform and port, each a list of (key value) pairs.
  const Bottle self = admin(Bottle{vocab("prop"), vocab("get"), "/test/src"});
  REQUIRE(self.size() == 4);
  CHECK(self[0].as_list()[0].as_string() == "sched");
  CHECK(self[1].as_list()[0].as_string() == "process");
  CHECK(self[1].to_text().find("(pid " + std::to_string(::getpid()) + ")") != std::string::npos);
  CHECK(self[2].to_text() == "(platform ((hostname \"127.0.0.1\") (os Linux)))");
  CHECK(self[3].to_text() == "(port ((is_input 1) (is_output 1) (is_rpc 0) (type \"\")))");
  // A connection's name: its scheduling and QoS; a name that is neither: fail, as PortCore words it.
  CHECK(admin(Bottle{vocab("prop"), vocab("get"), "/test/dst"}).to_text() ==
        "(sched ((policy 0) (priority 0) (tid " +
            std::to_string(self[0].as_list()[1].as_list()[2].as_list()[1].as_int32()) + "))) (qos ((tos 0)))");
  CHECK(admin(Bottle{vocab("prop"), vocab("get"), "/test/nobody"}) ==
        Bottle{vocab("fail"), "cannot find any connection to/from /test/nobody"});
  // Properties are bounded: a peer cannot grow them without end, in number or in size.
  CHECK(admin(Bottle{vocab("prop"), vocab("set"), "big", std::string(Port::kMaxPropertyBytes + 1, 'x')}) ==
        Bottle{vocab("fail")});
  CHECK(admin(Bottle{vocab("prop"), vocab("get"), "big"}).empty());
  for (std::size_t i = 0; i < Port::kMaxProperties + 8; ++i)
    admin(Bottle{vocab("prop"), vocab("set"), std::string("k").append(std::to_string(i)), 1});
  CHECK(admin(Bottle{vocab("prop"), vocab("get")}).size() == Port::kMaxProperties);
}

TEST_CASE("RPC round trips over text_ack and tcp", "[yarp][loopback][rpc]") {
  NameServer server;
  NameClient names(server.address());
  Port world("/test/MoBeE/world", &names);
  world.set_replier([](const Bottle& req, const Received&) {
    if (req.size() >= 1 && req[0].to_text() == "mk") return Bottle{"sph1"};
    return Bottle{"Object", req.size() > 1 ? req[1].to_text() : "?", "not found."};
  });
  for (Carrier carrier : {Carrier::text_ack, Carrier::tcp, Carrier::fast_tcp}) {
    INFO(carrier_name(carrier));
    OutputConnection rpc = OutputConnection::open(names, "/test/MoBeE/world", "/test/client", {carrier});
    CHECK(rpc.rpc(Bottle::from_text("mk sph 0.05 0.1 0.2 0.3")) == Bottle{"sph1"});
    CHECK(rpc.rpc(Bottle::from_text("set cup9 1 2 3")).to_text() == "Object cup9 \"not found.\"");
    CHECK(rpc.rpc(Bottle{"a \"quoted\" (string)"}).size() == 3);
  }
  // Without a replier the reply is empty.
  Port quiet("/test/quiet", &names);
  OutputConnection q = OutputConnection::open(names, "/test/quiet", "/test/client", {Carrier::text_ack});
  CHECK(q.rpc(Bottle{"ping"}).empty());
  CHECK(quiet.read(Millis(1000)));
  CHECK_THROWS_AS(OutputConnection::open(names, "/test/nobody", "/x"), NetworkError);
}

TEST_CASE("a port survives garbage and broken peers", "[yarp][loopback][malformed]") {
  NameServer server;
  NameClient names(server.address());
  Port in("/test/robust", &names);
  for (const std::string& junk :
       {std::string("GET / HTTP/1.1\r\n\r\n"), carrier_magic(Carrier::tcp) + "\xff\xff\xff\x7f",
        encode_handshake(Carrier::tcp, "/x") + yarp_int(10) + std::string(30, '\xff'),
        encode_handshake(Carrier::fast_tcp, "/x") + encode_message(Message::data(std::string("\x00\x01", 2))),
        encode_handshake(Carrier::text_ack, "/x") + "d\r\n(unbalanced\r\n"}) {
    Socket s = Socket::connect("127.0.0.1", in.contact().port);
    s.write_all(junk);
    s.close();
  }
  // A truncated frame: header then hang-up.
  {
    Socket s = Socket::connect("127.0.0.1", in.contact().port);
    s.write_all(encode_handshake(Carrier::tcp, "/x"));
    cv::Mat frame(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
    const std::string m = encode_message(image_message(frame));
    s.write_all(m.substr(0, m.size() / 2));
  }
  OutputConnection ok = OutputConnection::open(names, "/test/robust", "/test/good");
  ok.write(Bottle{"still", "here"});
  std::optional<Received> r;
  for (int i = 0; i < 10; ++i) {  // the broken fast_tcp message above may arrive first
    r = in.read(Millis(2000));
    if (!r || r->sender == "/test/good") break;
  }
  REQUIRE(r);
  CHECK(r->bottle() == Bottle{"still", "here"});
  // The name server too.
  {
    Socket s = Socket::connect("127.0.0.1", server.port());
    s.write_all("NAME_SERVER register\n\xff\xfe garbage\n");
  }
  CHECK(names.query("/test/robust"));
}
