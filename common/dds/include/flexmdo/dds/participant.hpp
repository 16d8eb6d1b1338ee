#pragma once
// A DDS domain participant created from an XML profile, with typed topics,
// writers and readers. The default profile keeps all traffic on this host
// (SHM + UDP on 127.0.0.1): deploy/profiles/loopback.xml.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace flexmdo::dds {

/// How a participant is made. Empty or negative fields take the environment
/// (FLEXMDO_DDS_PROFILES, FLEXMDO_DDS_PROFILE, FLEXMDO_DOMAIN_ID), then the
/// built-in defaults.
struct ParticipantOptions {
  /// XML profiles files, ':'-separated, all loaded. Default:
  /// $FLEXMDO_DDS_PROFILES, else qos.xml and loopback.xml of
  /// share/flexmdo/profiles beside the executable's folder (build/share, or
  /// <prefix>/share when installed): copies of deploy/profiles.
  std::string profiles_file;
  /// Participant profile in that file. Default: $FLEXMDO_DDS_PROFILE, else
  /// "flexmdo_loopback" (SHM + UDPv4 on 127.0.0.1).
  std::string participant_profile;
  /// DDS domain id in [0, 232]. -1: $FLEXMDO_DOMAIN_ID, else 0.
  int domain_id = -1;
  /// Participant name shown to other participants (e.g. "flexmdo-loads").
  std::string name;
  /// IPv4:port of a Fast DDS discovery server; empty: $FLEXMDO_DISCOVERY_SERVER,
  /// and when that is empty too, the profile's own discovery (loopback).
  std::string discovery_server;
  /// With a discovery server: be a SUPER_CLIENT (sees every topic; monitors).
  bool super_client = false;
};

/// Options with every default resolved (what a participant actually used).
ParticipantOptions resolve(const ParticipantOptions& options);

/// How Fast DDS numbers a participant's ports: base + domain_gain * domain +
/// offset + participant_gain * id, for each unicast offset (metatraffic d1,
/// user data d3). The SHM transport names a port's segment
/// <shm directory>/fastrtps_port<port>.
struct ShmPortRule {
  std::uint32_t base = 7400;
  std::uint32_t domain_gain = 250;
  std::uint32_t participant_gain = 2;
  std::vector<std::uint32_t> offsets = {10, 11};
};

/// The SHM segment file of `port` in `shm_directory` (/dev/shm on Linux).
std::string shm_port_file(const std::string& shm_directory, std::uint32_t port);

/// The order in which a participant of `domain_id` tries the ids 0..119:
/// those with no SHM port segment in `shm_directory` first, shuffled by
/// `seed`, then those with one (a live participant's, or one left by a
/// killed process, which peers would still write to), shuffled too.
std::vector<int> participant_id_order(std::uint32_t domain_id, const ShmPortRule& rule,
                                      const std::string& shm_directory, std::uint32_t seed);

/// Error raised when DDS entities cannot be created (bad profile, domain...).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Owns a DomainParticipant with one publisher and one subscriber, and the
/// topics registered on it. Not copyable; destroy it last.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }
  /// The participant id this participant took (its ports follow from it).
  int participant_id() const;

  /// Topic `name` of IDL type PubSubType (e.g. flexmdo::EchoRequestPubSubType),
  /// registered on first use. Type names are fully scoped (flexmdo::EchoRequest)
  /// and no XTypes information is announced, so Cyclone DDS can match them.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
    return create_topic_locked(name, type);
  }

 private:
  eprosima::fastdds::dds::Topic* create_topic_locked(const std::string& name,
                                                     eprosima::fastdds::dds::TypeSupport type);

  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace flexmdo::dds
