// A peer's whole connection to a cgpip YARP port, over a real TCP socket on loopback: whatever it sends
// (handshake, carrier, framing, Bottles, images, admin commands, rpc), then a half-close, while this side
// reads every reply until the port closes. The port is the one `cgpip bridge` opens, with a replier, so
// rpc and admin paths run too. A sanitizer report, a crash or a hang (libFuzzer's -timeout) is a finding. Each
// input waits until the port has finished with its connection.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "cgpip/yarp/port.hpp"
#include "cgpip/yarp/socket.hpp"

using namespace cgpip::yarp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Port& port = []() -> Port& {
    Port::Options o;
    o.timeout = Millis(200);
    static Port p("/cgpip/fuzz/port", nullptr, o);
    p.set_replier([](const Bottle& request, const Received&) { return request; });
    return p;
  }();
  try {
    Socket s = Socket::connect("127.0.0.1", port.contact().port, Millis(2000));
    s.set_timeout(Millis(2000));
    s.write_all(std::string_view(reinterpret_cast<const char*>(data), size));
    s.shutdown_write();
    char sink[4096];
    while (s.wait_readable(Millis(2000))) s.read(sink, 1, "reply");
  } catch (const std::runtime_error&) {
    // The port closed the connection (EOF, a refused handshake, a reset): what it does with bad peers.
  }
  while (port.read(Millis(0))) {}
  // Until the port has let go of the connection, so that libFuzzer's leak check between inputs never catches its
  // thread half-way through a buffer (bounded: a hang would be the -timeout's finding anyway).
  for (int i = 0; i < 5000 && port.open_connections() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return 0;
}
