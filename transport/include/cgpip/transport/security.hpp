#pragma once
// DDS Security, through the authentication, access control and cryptography plugins that Cyclone DDS
// ships, for one participant. A security folder is what scripts/pki.sh makes for one
// principal: its certificate and key, the two authorities' certificates, and the signed governance and
// permissions. docs/cluster.md explains the roles and what each may publish.

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

namespace cgpip::transport {

// A security folder that is incomplete, unreadable, or a build without the plugins; the message names
// the file or the cause.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files of a security folder, in the order the plugins need them.
struct SecurityFiles {
  std::filesystem::path identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};

// Checks that `dir` holds every file and that each is a readable, non-empty regular file of sane size.
SecurityFiles security_files(const std::filesystem::path& dir);

// The folder of Cyclone's security plugins found when this was built, or empty: a build without them.
std::filesystem::path security_plugin_dir();

using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

// A participant QoS that loads the three plugins with the identity and documents of `dir`.
QosPtr secure_participant_qos(const std::filesystem::path& dir);

// A participant on `domain`, secured by the folder when one is given; the error names the cause (an
// untrusted certificate, a permissions document that does not cover the domain, a missing plugin).
dds_entity_t create_participant(dds_domainid_t domain, const std::optional<std::filesystem::path>& security);

}  // namespace cgpip::transport
