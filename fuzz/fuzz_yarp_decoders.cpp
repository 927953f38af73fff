// What a YARP peer's bytes are decoded by, each on its own: Bottles (binary, YARP 3 and 4 number codes, and
// text), images with their header, whole messages with their framing, and the connection handshake. The
// first byte picks the decoder. Decoders fail with a std::runtime_error naming the cause (ProtocolError);
// anything else, or a sanitizer report, is a finding.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "cgpip/yarp/bottle.hpp"
#include "cgpip/yarp/bytes.hpp"
#include "cgpip/yarp/image_header.hpp"
#include "cgpip/yarp/wire.hpp"

using namespace cgpip::yarp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 6) {
      case 0:
        Bottle::decode(bytes, YarpVersion::v3).to_text();
        break;
      case 1:
        Bottle::decode(bytes, YarpVersion::v4).to_text();
        break;
      case 2: {
        const Bottle b = Bottle::from_text(bytes);
        Bottle::decode(b.encode(YarpVersion::v3), YarpVersion::v3);
        break;
      }
      case 3:
        decode_image(bytes);
        break;
      case 4: {
        MemorySource in(bytes);
        const Message m = read_message(in, std::size_t{16} << 20);
        Bottle::decode(m.payload, YarpVersion::v3);
        break;
      }
      case 5: {
        MemorySource in(bytes);
        read_handshake(in);
        break;
      }
    }
  } catch (const std::runtime_error&) {}
  return 0;
}
