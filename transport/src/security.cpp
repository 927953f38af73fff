#include "cgpip/transport/security.hpp"

#include <system_error>

#include <dds/security/dds_security_api_defs.h>

namespace cgpip::transport {

namespace fs = std::filesystem;

namespace {

// A certificate, key or signed document is a few KiB; anything larger is not one of them.
constexpr std::uintmax_t kMaxSecurityFileBytes = std::uintmax_t{1} << 20;

fs::path checked_file(const fs::path& dir, const char* name) {
  const fs::path p = dir / name;
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec || !fs::exists(st))
    throw SecurityError("security folder " + dir.string() + ": " + name + " is missing (make it with scripts/pki.sh)");
  if (!fs::is_regular_file(st)) throw SecurityError("security folder " + dir.string() + ": " + name + " is not a file");
  const std::uintmax_t size = fs::file_size(p, ec);
  if (ec || size == 0) throw SecurityError("security folder " + dir.string() + ": " + name + " is empty");
  if (size > kMaxSecurityFileBytes)
    throw SecurityError("security folder " + dir.string() + ": " + name + " is " + std::to_string(size) +
                        " bytes, more than a certificate or signed document can be");
  return fs::absolute(p);
}

std::string file_uri(const fs::path& p) { return "file:" + p.string(); }

}  // namespace

SecurityFiles security_files(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw SecurityError("security folder " + dir.string() + " does not exist");
  SecurityFiles f;
  f.identity_ca = checked_file(dir, "identity_ca.pem");
  f.certificate = checked_file(dir, "cert.pem");
  f.private_key = checked_file(dir, "key.pem");
  f.permissions_ca = checked_file(dir, "permissions_ca.pem");
  f.governance = checked_file(dir, "governance.p7s");
  f.permissions = checked_file(dir, "permissions.p7s");
  return f;
}

fs::path security_plugin_dir() {
#ifdef CGPIP_DDS_SECURITY_DIR
  return CGPIP_DDS_SECURITY_DIR;
#else
  return {};
#endif
}

QosPtr secure_participant_qos(const fs::path& dir) {
  const SecurityFiles f = security_files(dir);
  const fs::path plugins = security_plugin_dir();
  if (plugins.empty())
    throw SecurityError("this build of cgpip found no DDS Security plugins (libdds_security_auth, _ac, _crypto)");
  QosPtr q(dds_create_qos(), &dds_delete_qos);
  const auto library = [&](const char* path_key, const char* init_key, const char* fini_key, const char* file,
                           const char* init, const char* fini) {
    const fs::path lib = plugins / file;
    std::error_code ec;
    if (!fs::is_regular_file(lib, ec)) throw SecurityError("the DDS Security plugin " + lib.string() + " is missing");
    dds_qset_prop(q.get(), path_key, lib.c_str());
    dds_qset_prop(q.get(), init_key, init);
    dds_qset_prop(q.get(), fini_key, fini);
  };
  library(DDS_SEC_PROP_AUTH_LIBRARY_PATH, DDS_SEC_PROP_AUTH_LIBRARY_INIT, DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE,
          "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  library(DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE,
          "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  library(DDS_SEC_PROP_ACCESS_LIBRARY_PATH, DDS_SEC_PROP_ACCESS_LIBRARY_INIT, DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE,
          "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  dds_qset_prop(q.get(), DDS_SEC_PROP_AUTH_IDENTITY_CA, file_uri(f.identity_ca).c_str());
  dds_qset_prop(q.get(), DDS_SEC_PROP_AUTH_IDENTITY_CERT, file_uri(f.certificate).c_str());
  dds_qset_prop(q.get(), DDS_SEC_PROP_AUTH_PRIV_KEY, file_uri(f.private_key).c_str());
  dds_qset_prop(q.get(), DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, file_uri(f.permissions_ca).c_str());
  dds_qset_prop(q.get(), DDS_SEC_PROP_ACCESS_GOVERNANCE, file_uri(f.governance).c_str());
  dds_qset_prop(q.get(), DDS_SEC_PROP_ACCESS_PERMISSIONS, file_uri(f.permissions).c_str());
  return q;
}

dds_entity_t create_participant(dds_domainid_t domain, const std::optional<fs::path>& security) {
  if (!security) return dds_create_participant(domain, nullptr, nullptr);
  const QosPtr q = secure_participant_qos(*security);
  const dds_entity_t p = dds_create_participant(domain, q.get(), nullptr);
  if (p < 0)
    throw SecurityError("DDS Security refused the participant of " + security->string() + " on domain " +
                        std::to_string(domain) + ": " + dds_strretcode(p) +
                        " (a certificate or permissions document that is not valid now, not signed by the "
                        "folder's authorities, or not for this domain; set CYCLONEDDS_URI tracing for the detail)");
  return p;
}

}  // namespace cgpip::transport
