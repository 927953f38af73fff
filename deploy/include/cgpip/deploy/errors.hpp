#pragma once
// What can go wrong in deploy, one class per case that a caller handles differently:
//
//   DeployError            the base: catch it for "any failure of deploy"; never thrown itself
//   ├─ ExportError         the folder is not a usable export: missing, no or a malformed export.json, a file it
//   │                      names is missing or outside the folder, an icVision export, an unreadable genome;
//   │                      the user fixes it (re-export), so `cgpip deploy` reports it as a usage error
//   ├─ PluginAbiError      an export or a plugin of another plugin ABI version than this cgpip's
//   ├─ BuildError          the compiler (or pkg-config) could not be run or failed (build_plugin.hpp)
//   ├─ PluginLoadError     the library cannot be loaded or is not a cgpip plugin
//   ├─ PluginRunError      the plugin reported a failure for one call
//   ├─ VerificationError   the plugin does not compute what the interpreter computes (verify_plugin.hpp)
//   └─ SampleFrameError    a frame to verify on cannot be read, or there are none
//
// Every message says what and where.

#include <stdexcept>
#include <string>

namespace cgpip::deploy {

class DeployError : public std::runtime_error {
 protected:
  explicit DeployError(const std::string& message) : std::runtime_error(message) {}
};

class ExportError : public DeployError {
 public:
  explicit ExportError(const std::string& message) : DeployError(message) {}
};

class PluginAbiError : public DeployError {
 public:
  explicit PluginAbiError(const std::string& message) : DeployError(message) {}
};

class PluginLoadError : public DeployError {
 public:
  explicit PluginLoadError(const std::string& message) : DeployError(message) {}
};

class PluginRunError : public DeployError {
 public:
  explicit PluginRunError(const std::string& message) : DeployError(message) {}
};

class SampleFrameError : public DeployError {
 public:
  explicit SampleFrameError(const std::string& message) : DeployError(message) {}
};

}  // namespace cgpip::deploy
