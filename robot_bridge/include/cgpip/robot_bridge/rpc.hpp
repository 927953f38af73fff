#pragma once
// The RPC seam of the bridge's robot-side logic: world_model and grasp call a plain function, so the tests can
// hand them a recording fake and the bridge a real connection. RpcLink is the real one, opened on first use
// through the name server and reopened after a failure, because MoBeE or the grasper may be restarted while the
// bridge runs. It speaks binary tcp with acks by default, as `yarp rpc` does: that exchange is in the captured
// YARP 3.7.2 traffic (data/rpc_reply_tcp), so its bytes are checked against the real thing. text_ack (ROBOT-INTERFACES.md
// 4: text sidesteps the 3.x/4.x float-tag split) is the choice for a YARP 4 robot.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "cgpip/yarp/bottle.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/port.hpp"

namespace cgpip::robot_bridge {

// Sends a request, returns the reply; throws (cgpip::yarp::NetworkError, ...) when the peer cannot be reached.
using Rpc = std::function<cgpip::yarp::Bottle(const cgpip::yarp::Bottle& request)>;
using Log = std::function<void(const std::string&)>;

// The text of a reply word, whether it came back as a string or a vocab (text_ack replies are strings).
std::string reply_word(const cgpip::yarp::Value& v);

class RpcLink {
 public:
  RpcLink(cgpip::yarp::NameClient& names, std::string port_name, std::string sender,
          cgpip::yarp::Millis timeout = cgpip::yarp::Millis(3000),
          cgpip::yarp::Carrier carrier = cgpip::yarp::Carrier::tcp,
          cgpip::yarp::YarpVersion version = cgpip::yarp::YarpVersion::v3);
  // Thread-safe; a failed call closes the connection, so the next one reconnects.
  cgpip::yarp::Bottle call(const cgpip::yarp::Bottle& request);
  Rpc as_rpc() {
    return [this](const cgpip::yarp::Bottle& b) { return call(b); };
  }
  const std::string& port_name() const { return port_name_; }

 private:
  cgpip::yarp::NameClient& names_;
  std::string port_name_, sender_;
  cgpip::yarp::Millis timeout_;
  cgpip::yarp::Carrier carrier_;
  cgpip::yarp::YarpVersion version_;
  std::mutex mutex_;
  std::optional<cgpip::yarp::OutputConnection> connection_;
};

}  // namespace cgpip::robot_bridge
