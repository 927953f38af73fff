// The name server's side: a peer's whole connection to cgpip's name server (the one the fake robot and the
// tests run) over real TCP, and the text a client parses: yarp.conf and registration reply lines. The first
// byte picks which. A sanitizer report, a crash or a hang is a finding. Each input waits until the server has
// finished with its connection, so that the leak check between inputs never catches a connection thread of the
// last one half-way through growing a string.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/socket.hpp"

using namespace cgpip::yarp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  static NameServer server;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: {
        Socket s = Socket::connect("127.0.0.1", server.port(), Millis(2000));
        s.set_timeout(Millis(2000));
        s.write_all(bytes);
        s.shutdown_write();
        char sink[1];
        while (s.wait_readable(Millis(2000))) s.read(sink, 1, "reply");
        break;
      }
      case 1:
        parse_yarp_conf(bytes);
        break;
      case 2:
        NameClient::parse_registration(bytes);
        break;
    }
  } catch (const std::runtime_error&) {}
  // Bounded: a connection that never ends would be the -timeout's finding anyway.
  for (int i = 0; i < 5000 && server.open_connections() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return 0;
}
