#include "cgpip/robot_bridge/rpc.hpp"

namespace cgpip::robot_bridge {

std::string reply_word(const cgpip::yarp::Value& v) {
  if (v.is_string()) return v.as_string();
  if (v.is_vocab()) return cgpip::yarp::vocab_text(v.as_vocab());
  return v.to_text();
}

RpcLink::RpcLink(cgpip::yarp::NameClient& names, std::string port_name, std::string sender, cgpip::yarp::Millis timeout,
                 cgpip::yarp::Carrier carrier, cgpip::yarp::YarpVersion version)
    : names_(names),
      port_name_(std::move(port_name)),
      sender_(std::move(sender)),
      timeout_(timeout),
      carrier_(carrier),
      version_(version) {}

cgpip::yarp::Bottle RpcLink::call(const cgpip::yarp::Bottle& request) {
  std::lock_guard lock(mutex_);
  try {
    if (!connection_ || !connection_->is_open())
      connection_ = cgpip::yarp::OutputConnection::open(names_, port_name_, sender_, {carrier_, version_, timeout_});
    return connection_->rpc(request);
  } catch (...) {
    connection_.reset();
    throw;
  }
}

}  // namespace cgpip::robot_bridge
