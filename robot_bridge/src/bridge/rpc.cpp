#include "cgpip/robot_bridge/bridge/rpc.hpp"

namespace cgpip::bridge {

std::string reply_word(const yarp::Value& v) {
  if (v.is_string()) return v.as_string();
  if (v.is_vocab()) return yarp::vocab_text(v.as_vocab());
  return v.to_text();
}

RpcLink::RpcLink(yarp::NameClient& names, std::string port_name, std::string sender, yarp::Millis timeout,
                 yarp::Carrier carrier)
    : names_(names), port_name_(std::move(port_name)), sender_(std::move(sender)), timeout_(timeout), carrier_(carrier) {}

yarp::Bottle RpcLink::call(const yarp::Bottle& request) {
  std::lock_guard lock(mutex_);
  try {
    if (!connection_ || !connection_->is_open())
      connection_ = yarp::OutputConnection::open(names_, port_name_, sender_,
                                                 {carrier_, yarp::YarpVersion::v3, timeout_});
    return connection_->rpc(request);
  } catch (...) {
    connection_.reset();
    throw;
  }
}

}  // namespace cgpip::bridge
