#include "flexmdo/dds/status.hpp"

#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"

#include <unistd.h>

#include <algorithm>
#include <random>

namespace flexmdo::dds {

namespace fdds = eprosima::fastdds::dds;

Identity make_identity(const std::string& service_kind, const std::string& implementation) {
  Identity id;
  id.service_kind = service_kind;
  id.implementation = implementation;
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown-host");
  id.host = host;
  id.pid = static_cast<int>(getpid());
  std::random_device rd;
  char nonce[9];
  std::snprintf(nonce, sizeof(nonce), "%08x", static_cast<unsigned>(rd()));
  id.instance_id = id.host + "/" + std::to_string(id.pid) + "/" + nonce;
  return id;
}

StatusPublisher::StatusPublisher(Participant& participant, Identity identity,
                                 std::string request_topic, StatusOptions options)
    : identity_(std::move(identity)),
      options_(options),
      writer_(participant, kStatusTopic, profile::kStatusWriter) {
  require_in_range("StatusOptions", "period_s", options_.period_s, 1e-3, 60.0);
  require_in_range("StatusOptions", "min_interval_s", options_.min_interval_s, 0.0, options_.period_s);
  if (!(options_.lease_s > options_.period_s)) {
    throw InvalidInput("StatusOptions::lease_s = " + format_value(options_.lease_s) +
                       " must be greater than period_s = " + format_value(options_.period_s));
  }
  status_.instance_id(identity_.instance_id);
  status_.service_kind(identity_.service_kind);
  status_.implementation(identity_.implementation);
  status_.version(identity_.version);
  status_.host(identity_.host);
  status_.pid(identity_.pid);
  status_.state(flexmdo::SERVICE_STARTING);
  status_.lease_s(options_.lease_s);
  status_.request_topic(std::move(request_topic));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publish_locked();
  }
  thread_ = std::thread([this] { run(); });
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    status_.state(flexmdo::SERVICE_STOPPING);
    publish_locked();
  }
  wake_.notify_all();
  thread_.join();
  writer_.wait_for_acknowledgments(0.5);
  writer_.dispose(status_);
  writer_.wait_for_acknowledgments(0.5);
}

namespace {

bool is_working_state(flexmdo::ServiceState s) {
  return s == flexmdo::SERVICE_IDLE || s == flexmdo::SERVICE_BUSY;
}

}  // namespace

void StatusPublisher::set_state(flexmdo::ServiceState state) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (status_.state() == state) return;
  const bool urgent = !is_working_state(state) || !is_working_state(status_.state());
  status_.state(state);
  if (state == flexmdo::SERVICE_BUSY) busy_since_publish_ = true;
  changed_locked(urgent);
}

void StatusPublisher::set_queue_length(unsigned queue_length) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (status_.queue_length() == queue_length) return;
  status_.queue_length(queue_length);
  changed_locked(false);
}

void StatusPublisher::count_request(bool failed) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_.requests_served(status_.requests_served() + 1);
  if (failed) status_.requests_failed(status_.requests_failed() + 1);
}

std::uint64_t StatusPublisher::samples_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_written_;
}

void StatusPublisher::changed_locked(bool urgent) {
  if (urgent || std::chrono::steady_clock::now() - last_publish_ >= seconds(options_.min_interval_s)) {
    publish_locked();
  } else if (!pending_) {
    pending_ = true;
    wake_.notify_all();  // the thread publishes it at last_publish_ + min_interval_s
  }
}

// A worker that was busy at some time since the last sample but is idle now
// is shown busy (it worked in that interval; requests shorter than the
// interval would otherwise never show), and the idle goes out one interval
// later unless it is busy again by then.
void StatusPublisher::publish_locked() {
  const flexmdo::ServiceState actual = status_.state();
  const bool show_busy = busy_since_publish_ && actual == flexmdo::SERVICE_IDLE;
  if (show_busy) status_.state(flexmdo::SERVICE_BUSY);
  status_.time_stamp_unix_ns(unix_time_ns());
  last_publish_ = std::chrono::steady_clock::now();
  pending_ = show_busy;
  busy_since_publish_ = false;
  ++samples_written_;
  try {
    writer_.write(status_);
  } catch (const DdsError&) {
    // A status sample that cannot be sent now is sent again next period.
  }
  status_.state(actual);
}

// Publishes every period_s after the last sample (a change is a heartbeat
// too), and a pending change min_interval_s after the last sample.
void StatusPublisher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    const auto due = last_publish_ + seconds(pending_ ? options_.min_interval_s : options_.period_s);
    if (std::chrono::steady_clock::now() >= due) {
      publish_locked();
      continue;
    }
    wake_.wait_until(lock, due);
  }
}

StatusTracker::StatusTracker(Participant& participant)
    : reader_(participant, kStatusTopic, profile::kStatusReader) {
  thread_ = std::thread([this] { run(); });
  reader_.listen([this] { take_samples(); });
}

StatusTracker::~StatusTracker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

bool StatusTracker::live_locked(const Entry& e, std::chrono::steady_clock::time_point now) const {
  if (e.gone || e.status.state() == flexmdo::SERVICE_STOPPING ||
      e.status.state() == flexmdo::SERVICE_STALLED) {
    return false;
  }
  const double lease = e.status.lease_s() > 0 ? e.status.lease_s() : 2.0;
  return now - e.last_heard <= seconds(lease);
}

// On the DDS thread that received them: every status sample there is.
void StatusTracker::take_samples() {
  flexmdo::ServiceStatus sample;
  fdds::SampleInfo info;
  bool taken = false;
  while (reader_.take_now(sample, info)) {
    std::lock_guard<std::mutex> lock(mutex_);
    take_locked(sample, info);
    ++samples_taken_;
    taken = true;
  }
  if (taken) changed_.notify_all();
}

// The watchers, on this tracker's thread, each time samples were taken.
void StatusTracker::run() {
  std::uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || samples_taken_ != seen; });
      if (stop_) return;
      seen = samples_taken_;
    }
    std::lock_guard<std::mutex> lock(watchers_mutex_);
    for (auto& [id, notify] : watchers_) notify();
  }
}

std::uint64_t StatusTracker::watch(std::function<void()> notify) {
  std::lock_guard<std::mutex> lock(watchers_mutex_);
  watchers_.emplace(++next_watcher_, std::move(notify));
  return next_watcher_;
}

void StatusTracker::unwatch(std::uint64_t id) {
  std::lock_guard<std::mutex> lock(watchers_mutex_);
  watchers_.erase(id);
}

void StatusTracker::take_locked(const flexmdo::ServiceStatus& sample, const fdds::SampleInfo& info) {
  if (info.valid_data) {
    const auto writer = info.sample_identity.writer_guid().guidPrefix;
    const bool known = entries_.count(sample.instance_id()) != 0;
    auto& e = entries_[sample.instance_id()];
    if (!known) {
      e.participant = writer;
    } else if (!(e.participant == writer)) {
      ++impersonations_;  // another participant claims this instance id: not believed
      return;
    }
    e.status = sample;
    e.last_heard = std::chrono::steady_clock::now();
    e.gone = info.instance_state != fdds::ALIVE_INSTANCE_STATE;
    handles_[info.instance_handle] = sample.instance_id();
  } else {
    // Disposal, or DDS liveliness lost for every writer of the instance.
    auto h = handles_.find(info.instance_handle);
    if (h != handles_.end()) {
      auto e = entries_.find(h->second);
      const bool foreign_disposal =
          info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE && e != entries_.end() &&
          info.sample_identity.writer_guid() != eprosima::fastrtps::rtps::GUID_t::unknown() &&
          !(info.sample_identity.writer_guid().guidPrefix == e->second.participant);
      if (foreign_disposal) {
        ++impersonations_;
      } else if (e != entries_.end()) {
        e->second.gone = true;
      }
    }
  }
}

std::vector<flexmdo::ServiceStatus> StatusTracker::live(const std::string& kind) const {
  const auto now = std::chrono::steady_clock::now();
  std::vector<std::pair<std::chrono::steady_clock::time_point, flexmdo::ServiceStatus>> found;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, e] : entries_) {
      if ((kind.empty() || e.status.service_kind() == kind) && live_locked(e, now)) {
        found.emplace_back(e.last_heard, e.status);
      }
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<flexmdo::ServiceStatus> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::vector<std::pair<flexmdo::ServiceStatus, bool>> StatusTracker::all() const {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<flexmdo::ServiceStatus, bool>> out;
  for (const auto& [id, e] : entries_) out.emplace_back(e.status, live_locked(e, now));
  return out;
}

bool StatusTracker::is_live(const std::string& instance_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(instance_id);
  return it != entries_.end() && live_locked(it->second, std::chrono::steady_clock::now());
}

std::optional<eprosima::fastrtps::rtps::GuidPrefix_t> StatusTracker::participant_of(
    const std::string& instance_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(instance_id);
  if (it == entries_.end()) return std::nullopt;
  return it->second.participant;
}

std::uint64_t StatusTracker::impersonations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impersonations_;
}

bool StatusTracker::wait_for(const std::string& kind, std::size_t count, double timeout_s) const {
  const auto end = std::chrono::steady_clock::now() + seconds(timeout_s);
  while (live(kind).size() < count) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace flexmdo::dds
