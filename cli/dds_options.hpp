#pragma once
// How the cluster commands reach each other: the DDS domain, and whether to stay on this machine.

#include <cstdint>
#include <string>

#include <dds/dds.h>
#include <CLI/CLI.hpp>

namespace cgpip {

struct DdsArgs {
  std::uint32_t domain = 0;
  bool loopback = false;
  std::string security;  // a folder of scripts/pki.sh; empty: no DDS Security
};

void add_dds_options(CLI::App& cmd, DdsArgs& args);

// A DDS participant on the chosen domain. Without --loopback, Cyclone's own configuration applies
// (CYCLONEDDS_URI: interface, peers; see docs/cluster.md). With --security, it authenticates with the
// folder's certificate, and DDS Security's permissions say what it may publish and read.
class DdsParticipant {
 public:
  explicit DdsParticipant(const DdsArgs& args);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;
  dds_entity_t get() const { return participant_; }

 private:
  dds_entity_t domain_ = 0, participant_ = 0;
};

}  // namespace cgpip
