#pragma once
// Service status announcements (topic flexmdo/status) and their tracking.
// A service publishes its status every period and on each change, a change
// between busy and idle (or of its queue) at most every min_interval_s, the
// latest state then (a worker of short requests flips hundreds of times a
// second, and every reader of the topic would take each flip); a tracker
// keeps the live ones: a service that disposed its status, lost DDS
// liveliness, stayed silent for longer than its lease, or announced
// SERVICE_STALLED is not live.
//
// The tracker binds each instance id to the DDS participant that first
// announced it (the GUID prefix of its status writer); a later announcement
// of the same id from another participant is ignored and counted. A request
// client believes a reply only when it comes from a writer of the bound
// participant, so a process that copies a worker's instance id from the
// open status topic cannot answer in its name.
#include "flexmdo/dds/entities.hpp"

#include "statusPubSubTypes.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace flexmdo::dds {

/// Who this process is, as it announces itself.
struct Identity {
  std::string service_kind;     ///< loads, panel-sizer, ...
  std::string implementation;   ///< executable name, e.g. flexmdo-condensation-beam
  std::string version = FLEXMDO_VERSION;  ///< the CMake project version
  std::string host;             ///< filled by make_identity
  int pid = 0;                  ///< filled by make_identity
  std::string instance_id;      ///< host/pid/nonce, filled by make_identity
};

/// Identity with host, pid and a unique instance id filled in.
Identity make_identity(const std::string& service_kind, const std::string& implementation);

struct StatusOptions {
  /// Time between two status samples [s], in (0, 60].
  double period_s = 0.5;
  /// A service silent for longer than this is gone [s]; > period_s.
  double lease_s = 2.0;
  /// Least time between two samples for a busy/idle or queue change [s], in
  /// [0, period_s]; the change is published then, coalesced with any later
  /// one, and a busy spell that began in the interval shows as busy even if
  /// it has ended (the idle follows an interval later). Starting, stalled
  /// and stopping are published at once.
  double min_interval_s = 0.25;
};

/// Publishes this process's ServiceStatus until destroyed; the destructor
/// announces SERVICE_STOPPING and disposes the instance.
class StatusPublisher {
 public:
  StatusPublisher(Participant& participant, Identity identity, std::string request_topic,
                  StatusOptions options = {});
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  void set_state(flexmdo::ServiceState state);
  void set_queue_length(unsigned queue_length);
  void count_request(bool failed);
  const Identity& identity() const { return identity_; }
  /// Samples written so far (for tests and benchmarks).
  std::uint64_t samples_written() const;

 private:
  void publish_locked();
  void changed_locked(bool urgent);
  void run();

  Identity identity_;
  StatusOptions options_;
  Writer<flexmdo::ServiceStatusPubSubType> writer_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  flexmdo::ServiceStatus status_;
  std::chrono::steady_clock::time_point last_publish_{};
  bool pending_ = false;
  bool busy_since_publish_ = false;  // a busy spell began since the last sample
  std::uint64_t samples_written_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

/// Keeps the latest status of every service it hears of.
class StatusTracker {
 public:
  explicit StatusTracker(Participant& participant);
  ~StatusTracker();
  StatusTracker(const StatusTracker&) = delete;
  StatusTracker& operator=(const StatusTracker&) = delete;

  /// Live services of a kind (all kinds when empty), most recently heard first.
  std::vector<flexmdo::ServiceStatus> live(const std::string& service_kind = "") const;
  /// Every service heard of, with whether it is live now.
  std::vector<std::pair<flexmdo::ServiceStatus, bool>> all() const;
  bool is_live(const std::string& instance_id) const;
  /// The participant (GUID prefix) bound to an instance id; nullopt when unknown.
  std::optional<eprosima::fastrtps::rtps::GuidPrefix_t> participant_of(const std::string& instance_id) const;
  /// Announcements ignored because another participant claimed a bound id.
  std::uint64_t impersonations() const;
  /// Waits until at least `count` live services of the kind are known.
  bool wait_for(const std::string& service_kind, std::size_t count, double timeout_s) const;
  /// Status writers matched with this tracker's reader (every announcing
  /// service's, once discovered).
  int matched_status_writers() const { return reader_.matched(); }
  /// Calls `notify` on the tracker's thread after status samples are taken
  /// (no tracker lock held; it may call live()), until unwatch(id). A
  /// RequestClient sends a call that waits for a worker as soon as one is heard.
  std::uint64_t watch(std::function<void()> notify);
  /// Ends a watch; when it returns, that `notify` is not running and will not run.
  void unwatch(std::uint64_t id);

 private:
  struct Entry {
    flexmdo::ServiceStatus status;
    std::chrono::steady_clock::time_point last_heard;
    eprosima::fastrtps::rtps::GuidPrefix_t participant;
    bool gone = false;
  };
  bool live_locked(const Entry& entry, std::chrono::steady_clock::time_point now) const;
  void run();
  void take_samples();
  void take_locked(const flexmdo::ServiceStatus& sample, const eprosima::fastdds::dds::SampleInfo& info);

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, Entry> entries_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::string> handles_;
  std::uint64_t impersonations_ = 0;
  std::mutex watchers_mutex_;  // held while the watchers run
  std::map<std::uint64_t, std::function<void()>> watchers_;
  std::uint64_t next_watcher_ = 0;
  std::uint64_t samples_taken_ = 0;  // under mutex_: the watchers' thread runs when it moves
  bool stop_ = false;
  std::thread thread_;
  // Last: destroyed first, so no status callback runs into a member already
  // gone. Listened to: the samples are taken on the DDS thread that received
  // them, and no thread wakes 20 times a second to poll (docs/dds-layer.md,
  // "Idle wake-ups").
  Reader<flexmdo::ServiceStatusPubSubType> reader_;
};

}  // namespace flexmdo::dds
