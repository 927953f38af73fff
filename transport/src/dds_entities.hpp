#pragma once
// Creating DDS entities with errors that say what failed, and waitsets that wake on data.

#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

namespace cgpip::transport::detail {

inline dds_entity_t checked(dds_entity_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("DDS: cannot create the ") + what + ": " + dds_strretcode(e));
  return e;
}

inline dds_entity_t topic(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
  return checked(dds_create_topic(participant, type, name, nullptr, nullptr), name);
}

// A reader or writer of its own topic `name` (one participant may hold a topic several times).
inline dds_entity_t reader(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name,
                           const dds_qos_t* qos) {
  return checked(dds_create_reader(participant, topic(participant, type, name), qos, nullptr), name);
}
inline dds_entity_t writer(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name,
                           const dds_qos_t* qos) {
  return checked(dds_create_writer(participant, topic(participant, type, name), qos, nullptr), name);
}

// A waitset that wakes when any of `readers` has data, so a message is handled as soon as it arrives.
inline dds_entity_t data_waitset(dds_entity_t participant, std::initializer_list<dds_entity_t> readers) {
  const dds_entity_t ws = checked(dds_create_waitset(participant), "waitset");
  for (const dds_entity_t reader : readers) {
    const dds_entity_t cond = checked(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition");
    if (dds_waitset_attach(ws, cond, reader) < 0) throw std::runtime_error("DDS: cannot attach the read condition");
  }
  return ws;
}

// Whether `writer` has a matched reader and `reader` a matched writer: both directions of a
// request/reply pair are discovered.
inline bool matched_both_ways(dds_entity_t writer, dds_entity_t reader) {
  dds_publication_matched_status_t pub{};
  dds_subscription_matched_status_t sub{};
  dds_get_publication_matched_status(writer, &pub);
  dds_get_subscription_matched_status(reader, &sub);
  return pub.current_count > 0 && sub.current_count > 0;
}

// The participant of a writer that `reader` matched: who sent a sample, whatever the sample says of itself.
// Under DDS Security that participant authenticated with its certificate. Nothing when it is gone.
inline std::optional<dds_guid_t> participant_of_writer(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, writer);
  if (!e) return std::nullopt;
  const dds_guid_t guid = e->participant_key;
  dds_builtintopic_free_endpoint(e);
  return guid;
}

}  // namespace cgpip::transport::detail
