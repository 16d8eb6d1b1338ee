#pragma once
// The dashboard's state, with no DDS and no HTTP in it: the samples a
// watcher receives (as JSON, watch::to_json and loads::to_json) become
// "parts" of the page (services, progress and summary per study, the latest
// load set per study), and every change an event that browsers get over
// server-sent events. Thread-safe: DDS readers apply, HTTP threads read.
#include <nlohmann/json.hpp>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace flexmdo::dashboard {

/// One change of the page: part (services, progress, summary, load_set),
/// key (a study id; empty for services) and the part's new content.
struct Event {
  std::uint64_t sequence = 0;
  std::string part, key;
  nlohmann::json data;
};

class View {
 public:
  /// The live services, one entry each (watch::to_json of ServiceStatus plus "live").
  void set_services(nlohmann::json services);
  /// A StudyProgress sample (watch::to_json): the study's progress line.
  void apply_progress(const nlohmann::json& progress);
  /// A StudySummary sample (watch::to_json).
  void apply_summary(const nlohmann::json& summary);
  /// A LoadSet sample (loads::to_json): kept when it is the study's latest iteration.
  void apply_load_set(const nlohmann::json& load_set);
  /// A sample of any of the above, told apart by its fields (a line of
  /// `flexmdo-monitor echo`); false when it is none of them.
  bool apply_any(const nlohmann::json& sample);

  /// Every current part as events (what a browser that connects gets first).
  std::vector<Event> snapshot() const;
  /// The events after `sequence`, waiting up to timeout_s for one. Sets
  /// `stale` when the log no longer holds them (send a snapshot instead).
  std::vector<Event> wait_after(std::uint64_t sequence, double timeout_s, bool& stale) const;
  /// The last event's sequence number (0: none yet).
  std::uint64_t sequence() const;
  /// Samples applied so far, by part.
  std::map<std::string, std::uint64_t> counts() const;

 private:
  void publish_locked(const std::string& part, const std::string& key, nlohmann::json data);

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::map<std::string, nlohmann::json>> parts_;  // part -> key -> data
  std::deque<Event> log_;
  std::uint64_t sequence_ = 0;
  std::map<std::string, std::uint64_t> counts_;
};

/// Which part a sample (a line of `flexmdo-monitor echo`) feeds, told apart
/// by its fields: "load_set", "summary", "progress", "services", or "" for
/// none of them.
std::string part_of(const nlohmann::json& sample);

/// The page's view of a load set: per component, the stations and, per load
/// quantity, the 1 g loads and the envelope's maximum and minimum at each
/// station with the gust that set each; the roots (watch::root_loads); the
/// header line the monitor prints.
nlohmann::json load_set_view(const nlohmann::json& load_set);

/// One server-sent event: "event: change\ndata: {...}\n\n".
std::string sse_text(const Event& e);

}  // namespace flexmdo::dashboard
