#include "dds_options.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "cgpip/transport/loopback_domain.hpp"
#include "cgpip/transport/security.hpp"

namespace cgpip {

void add_dds_options(CLI::App& cmd, DdsArgs& a) {
  cmd.add_option("--domain", a.domain, "DDS domain id; the server, its islands and its clients share one")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  cmd.add_flag("--loopback", a.loopback, "Talk over 127.0.0.1 only, without multicast (one machine)");
  cmd.add_option("--security", a.security,
                 "DDS Security: this principal's folder from scripts/pki.sh (certificate, key, signed governance "
                 "and permissions); every peer of the cluster must use one (docs/cluster.md)")
      ->type_name("DIR")
      ->envname("CGPIP_SECURITY");
}

DdsParticipant::DdsParticipant(const DdsArgs& a) {
  if (a.loopback) {
    domain_ = transport::create_loopback_domain(a.domain);
    if (domain_ < 0)
      throw std::runtime_error("DDS: cannot create the loopback domain " + std::to_string(a.domain) + ": " +
                               dds_strretcode(domain_));
  }
  std::optional<std::filesystem::path> security;
  if (!a.security.empty()) security = a.security;
  try {
    participant_ = transport::create_participant(a.domain, security);
  } catch (...) {
    if (domain_ > 0) dds_delete(domain_);
    throw;
  }
  if (participant_ < 0) {
    if (domain_ > 0) dds_delete(domain_);
    throw std::runtime_error("DDS: cannot join domain " + std::to_string(a.domain) + ": " +
                             dds_strretcode(participant_) + " (check CYCLONEDDS_URI)");
  }
}

DdsParticipant::~DdsParticipant() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

}  // namespace cgpip
