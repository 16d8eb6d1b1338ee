#include "flexmdo/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <fastrtps/utils/IPLocator.h>

#include "flexmdo/util/checksum.hpp"

#include <cstdlib>
#include <algorithm>
#include <random>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <sstream>

namespace flexmdo::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// The participant ids this process holds, by domain. Fast DDS refuses a
// second participant of one id in a process ("RTPSParticipant with the same
// ID already exists"), and 2.9 does not always recover from that refusal: a
// test that makes and destroys three participants at once, 24 times, then
// crashed or made a participant nobody heard (2 runs in 17). So a process
// never tries an id it holds, and two threads never choose at once.
std::mutex held_ids_mutex;
std::set<std::pair<int, int>> held_ids;

std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return (value != nullptr && *value != '\0') ? std::string(value) : fallback;
}

// qos.xml:loopback.xml of share/flexmdo/profiles beside the running
// executable's folder (build/bin or build/tests -> build/share; <prefix>/bin
// -> <prefix>/share), so a build or an installed tree can be moved.
std::string default_profiles_files() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    throw DdsError("cannot find this executable (/proc/self/exe: " + ec.message() +
                   ") to locate its DDS profiles; set FLEXMDO_DDS_PROFILES");
  }
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "flexmdo" / "profiles";
  if (!std::filesystem::exists(dir / "qos.xml")) {
    throw DdsError("the default DDS profiles are not in " + dir.string() +
                   " (share/flexmdo/profiles beside the executable's folder, made by the build and by "
                   "cmake --install); set FLEXMDO_DDS_PROFILES to qos.xml:loopback.xml of deploy/profiles");
  }
  return (dir / "qos.xml").string() + ":" + (dir / "loopback.xml").string();
}

// Participant ids of one domain on one host: ports 7410 + 250 domain + 2 id
// stay below the next domain's for id < 120.
constexpr std::uint32_t kParticipantIds = 120;
const char* const kShmDirectory = "/dev/shm";

std::mutex g_profiles_mutex;
std::set<std::string> g_loaded_profiles;
std::set<std::uint64_t> g_loaded_contents;

void load_profiles_once(const std::string& file) {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_loaded_profiles.count(file) != 0) return;
  std::ifstream in(file, std::ios::binary);
  if (!in.good()) {
    throw DdsError("DDS profiles file '" + file +
                   "' cannot be read; set FLEXMDO_DDS_PROFILES or --dds-profiles to an XML "
                   "profiles file such as deploy/profiles/loopback.xml");
  }
  // A copy of a file loaded already (deploy/profiles/qos.xml and the build's
  // share/flexmdo/profiles/qos.xml) is the same profiles: loading it again
  // would only make Fast DDS complain of duplicate names.
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::uint64_t content = fnv1a(text.data(), text.size());
  g_loaded_profiles.insert(file);
  if (!g_loaded_contents.insert(content).second) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profiles file '" + file +
                   "' was rejected by Fast DDS's XML parser; see its log lines above");
  }
}

}  // namespace

namespace {

std::vector<std::string> split_files(const std::string& list) {
  std::vector<std::string> files;
  std::stringstream in(list);
  std::string file;
  while (std::getline(in, file, ':')) {
    if (!file.empty()) files.push_back(file);
  }
  return files;
}

// FLEXMDO_DISCOVERY_SERVER=ip:port makes the participant a client of a Fast
// DDS discovery server (server id 0, the default of fast-discovery-server).
void apply_discovery_server(fdds::DomainParticipantQos& qos, const std::string& address,
                            bool super_client) {
  const auto colon = address.rfind(':');
  const std::string ip = address.substr(0, colon);
  const std::string port_text = colon == std::string::npos ? "11811" : address.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (!eprosima::fastrtps::rtps::IPLocator::isIPv4(ip) || end == port_text.c_str() ||
      *end != '\0' || port < 1 || port > 65535) {
    throw DdsError("FLEXMDO_DISCOVERY_SERVER = '" + address +
                   "' is not IPv4:port (for example 10.0.0.5:11811)");
  }
  eprosima::fastrtps::rtps::Locator_t locator;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, ip);
  locator.port = static_cast<uint32_t>(port);
  eprosima::fastrtps::rtps::RemoteServerAttributes server;
  server.ReadguidPrefix("44.53.00.5f.45.50.52.4f.53.49.4d.41");
  server.metatrafficUnicastLocatorList.push_back(locator);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = super_client ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                             : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
  qos.wire_protocol().builtin.initialPeersList.clear();
}

}  // namespace

ParticipantOptions resolve(const ParticipantOptions& options) {
  ParticipantOptions r = options;
  if (r.profiles_file.empty()) {
    r.profiles_file = env_or("FLEXMDO_DDS_PROFILES", "");
    if (r.profiles_file.empty()) r.profiles_file = default_profiles_files();
  }
  if (r.participant_profile.empty()) {
    r.participant_profile = env_or("FLEXMDO_DDS_PROFILE", "flexmdo_loopback");
  }
  if (r.domain_id < 0) {
    const std::string text = env_or("FLEXMDO_DOMAIN_ID", "0");
    char* end = nullptr;
    const long id = std::strtol(text.c_str(), &end, 10);
    if (end == text.c_str() || *end != '\0' || id < 0 || id > 232) {
      throw DdsError("FLEXMDO_DOMAIN_ID = '" + text +
                     "' is not a DDS domain id; allowed: an integer in [0, 232]");
    }
    r.domain_id = static_cast<int>(id);
  }
  if (r.domain_id > 232) {
    throw DdsError("ParticipantOptions::domain_id = " + std::to_string(r.domain_id) +
                   " is outside [0, 232]");
  }
  if (r.name.empty()) r.name = "flexmdo";
  if (r.discovery_server.empty()) r.discovery_server = env_or("FLEXMDO_DISCOVERY_SERVER", "");
  return r;
}

Participant::Participant(const ParticipantOptions& options) : options_(resolve(options)) {
  for (const auto& file : split_files(options_.profiles_file)) load_profiles_once(file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("participant profile '" + options_.participant_profile + "' is not in '" +
                   options_.profiles_file + "'; set FLEXMDO_DDS_PROFILE to one of its "
                   "<participant profile_name=...> entries");
  }
  qos.name(options_.name);
  if (!options_.discovery_server.empty()) {
    apply_discovery_server(qos, options_.discovery_server, options_.super_client);
  }
  // Fast DDS numbers participants from 0 and a new process takes the lowest
  // free id, so a process started after a SIGKILLed one takes its id and its
  // SHM port, and in 2.9 the others keep writing to the dead process's port
  // segment: the new process hears nothing (measured: 6 of 8 restarts deaf
  // after 6 s). A random id was not enough (CI: a serve took the id of an
  // orchestrator killed a test before, and no client heard it for 30 s). So
  // ids whose SHM port segment is still in /dev/shm, live or left by a
  // killed process, come last; a taken id fails creation and the next is tried.
  const bool profile_fixed_id = qos.wire_protocol().participant_id >= 0;
  std::vector<int> ids;
  if (!profile_fixed_id) {
    const auto& port = qos.wire_protocol().port;
    ShmPortRule rule;
    rule.base = port.portBase;
    rule.domain_gain = port.domainIDGain;
    rule.participant_gain = port.participantIDGain;
    rule.offsets = {port.offsetd1, port.offsetd3};
    std::random_device rd;
    ids = participant_id_order(static_cast<std::uint32_t>(options_.domain_id), rule, kShmDirectory, rd());
  } else {
    ids = {qos.wire_protocol().participant_id};
  }
  {
    std::lock_guard<std::mutex> lock(held_ids_mutex);
    for (std::size_t attempt = 0; attempt < ids.size() && participant_ == nullptr; ++attempt) {
      if (!profile_fixed_id && held_ids.count({options_.domain_id, ids[attempt]}) != 0) continue;
      qos.wire_protocol().participant_id = ids[attempt];
      participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), qos);
    }
    if (participant_ != nullptr) held_ids.insert({options_.domain_id, qos.wire_protocol().participant_id});
  }
  if (participant_ == nullptr) {
    throw DdsError("could not create a DDS participant on domain " +
                   std::to_string(options_.domain_id) + " with profile '" +
                   options_.participant_profile + "' of '" + options_.profiles_file + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("could not create the DDS publisher or subscriber");
  }
}

std::string shm_port_file(const std::string& shm_directory, std::uint32_t port) {
  return shm_directory + "/fastrtps_port" + std::to_string(port);
}

std::vector<int> participant_id_order(std::uint32_t domain_id, const ShmPortRule& rule,
                                      const std::string& shm_directory, std::uint32_t seed) {
  std::vector<int> free_ids;
  std::vector<int> held_ids;
  for (std::uint32_t id = 0; id < kParticipantIds; ++id) {
    bool held = false;
    for (const std::uint32_t offset : rule.offsets) {
      const std::uint32_t port = rule.base + rule.domain_gain * domain_id + offset + rule.participant_gain * id;
      std::error_code ec;
      held = held || std::filesystem::exists(shm_port_file(shm_directory, port), ec);
    }
    (held ? held_ids : free_ids).push_back(static_cast<int>(id));
  }
  std::mt19937 rng(seed);
  std::shuffle(free_ids.begin(), free_ids.end(), rng);
  std::shuffle(held_ids.begin(), held_ids.end(), rng);
  free_ids.insert(free_ids.end(), held_ids.begin(), held_ids.end());
  return free_ids;
}

int Participant::participant_id() const {
  return participant_->get_qos().wire_protocol().participant_id;
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    const int id = participant_id();
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    std::lock_guard<std::mutex> lock(held_ids_mutex);
    held_ids.erase({options_.domain_id, id});
  }
}

fdds::Topic* Participant::create_topic_locked(const std::string& name, fdds::TypeSupport type) {
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("could not register type '" + type.get_type_name() + "' for topic '" + name + "'");
  }
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw DdsError("could not create topic '" + name + "' of type '" + type.get_type_name() + "'");
  }
  topics_.emplace(name, t);
  return t;
}

}  // namespace flexmdo::dds
