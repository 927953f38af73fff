#pragma once
// Stand-in (see ../../README.md): yarp::os::Network.
namespace yarp::os {
class Network {
 public:
  // Initialises and, on destruction, finishes YARP's networking (here: nothing), as the real one does.
  Network() {}
  ~Network() {}
  static bool checkNetwork() { return true; }
};
}  // namespace yarp::os
