#pragma once
// Request/reply over DDS topics (Fast DDS 2.9 has no request/reply API).
//
// Protocol (docs/architecture.md, "Request/reply"):
//  - a request carries the client's request id and names the worker that must
//    serve it (Header::target_instance), chosen among the live workers that
//    the status topic lists, the least loaded first; other workers ignore it,
//    so several workers of one kind never do the same request;
//  - the worker answers REPLY_ACCEPTED when the request is still queued or
//    running accept_delay_s (50 ms) after it came, REPLY_PROGRESS every
//    progress_period_s while it waits or runs, then the final reply when it
//    is computed; a final reply within accept_delay_s is the acceptance (most
//    panel batches take a few ms: one message and its acknowledgement fewer);
//  - a reply counts only when it names the worker the request went to and
//    comes from a writer of the DDS participant that announced that worker
//    on the status topic (StatusTracker::participant_of); once accepted, a
//    final reply only from the writer that accepted it. Anything else is counted in
//    ClientStats::rejected_replies and dropped;
//  - accepted, then no REPLY_PROGRESS for stall_s: the worker is stalled (a
//    fake, or a handler stuck); the request goes to another worker;
//  - a handler still running handler_deadline_s after it started stops the
//    worker's progress messages and announces SERVICE_STALLED (not live, no
//    new work) until it ends;
//  - no acceptance within accept_timeout_s: the client sends the request
//    again to the same worker while it is live (a repeat is never computed
//    twice), the last attempt to another worker; the worker's status gone:
//    to another worker at once;
//  - accepted but no final reply within reply_poll_s: the client asks the
//    same worker again, which re-sends the reply if it was lost;
//  - a worker keeps its last replies and answers a repeated request from
//    that cache instead of computing it twice;
//  - nobody to serve within discovery_timeout_s, or no final reply within
//    timeout_s: the call fails with ServiceUnavailable, naming the service
//    and its topics.
#include "flexmdo/dds/entities.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace flexmdo::dds {

/// Raised by a call that nobody served: no worker running, or none answered.
class ServiceUnavailable : public DdsError {
 public:
  using DdsError::DdsError;
};

/// Timing and retry policy of one call.
struct CallOptions {
  /// Whole call, all attempts included [s], > 0.
  double timeout_s = 60.0;
  /// No REPLY_ACCEPTED this long after a send: send again [s], > 0.
  double accept_timeout_s = 1.0;
  /// Sends of one request at most, in [1, 100].
  int max_attempts = 4;
  /// Wait this long for a live worker before failing [s], >= 0.
  double discovery_timeout_s = 5.0;
  /// Accepted but no final reply this long after the last send: ask the same
  /// worker again (it re-sends a lost reply from its cache) [s], > 0.
  double reply_poll_s = 2.0;
  /// Accepted, then no REPLY_PROGRESS from the worker for this long: it is
  /// stalled, the request goes to another worker [s], > 0. Workers send
  /// progress every ServerOptions::progress_period_s (default 1 s).
  double stall_s = 10.0;
  /// A worker instance to send to first, when it is live and has not
  /// stalled this call (empty: the live worker with the fewest calls in
  /// flight). Resends choose as usual.
  std::string preferred_instance;
};

void validate(const CallOptions& options);

/// Counters of one client (for tests and benchmarks).
struct ClientStats {
  std::uint64_t sent = 0;               ///< first sends
  std::uint64_t resent = 0;             ///< sends after a missing acceptance or a lost worker
  std::uint64_t accepted = 0;           ///< REPLY_ACCEPTED received
  std::uint64_t replies = 0;            ///< final replies delivered to callers
  std::uint64_t duplicate_replies = 0;  ///< final replies for calls already answered
  std::uint64_t failed_calls = 0;       ///< calls that ended in ServiceUnavailable
  std::uint64_t polls = 0;              ///< repeats to an accepting worker for a missing reply
  std::uint64_t progress = 0;           ///< REPLY_PROGRESS received
  std::uint64_t stalls = 0;             ///< requests taken from a worker that sent no progress for stall_s
  std::uint64_t rejected_replies = 0;   ///< replies not from the worker's own participant or writer
};

/// Sends requests of type ReqPS::type and waits for RepPS::type replies.
/// Both types have a `header()` (flexmdo::Header); the reply also a `status()`.
/// Thread-safe: many calls may be outstanding at once.
template <class ReqPS, class RepPS>
class RequestClient {
 public:
  using Req = typename ReqPS::type;
  using Rep = typename RepPS::type;

  RequestClient(Participant& participant, ServiceTopics topics, Identity self,
                StatusTracker& tracker)
      : topics_(std::move(topics)),
        self_(std::move(self)),
        tracker_(tracker),
        writer_(participant, topics_.request_topic, profile::kRequestWriter),
        reader_(participant, topics_.reply_topic, profile::kRequestReader) {
    std::random_device rd;
    id_base_ = (static_cast<std::uint64_t>(rd()) << 32);
    thread_ = std::thread([this] { run(); });
    watch_ = tracker_.watch([this] { send_waiting(); });
    reader_.listen([this] { take_replies(); });
  }
  ~RequestClient() {
    tracker_.unwatch(watch_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    stop_changed_.notify_all();
    thread_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, p] : pending_) {
      p.promise.set_exception(std::make_exception_ptr(
          ServiceUnavailable("call to '" + topics_.service_kind + "' abandoned: client closed")));
      settled_locked();
    }
    // A reply still coming (the reader goes last) finds no call to answer.
    pending_.clear();
  }
  RequestClient(const RequestClient&) = delete;
  RequestClient& operator=(const RequestClient&) = delete;

  /// Sends `request` and returns the future final reply (its status may be an
  /// error answered by the service). The future throws ServiceUnavailable when
  /// nobody served the request.
  std::future<Rep> call_async(Req request, const CallOptions& options = {}) {
    validate(options);
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t id = id_base_ + (++counter_);
    request.header().request_id(id);
    request.header().sender_service(self_.service_kind);
    request.header().sender_implementation(self_.implementation);
    request.header().sender_instance(self_.instance_id);
    Pending& p = pending_[id];
    p.request = std::move(request);
    p.options = options;
    p.started = std::chrono::steady_clock::now();
    auto future = p.promise.get_future();
    ++stats_.sent;
    send_locked(p);
    if (run_idle_) stop_changed_.notify_one();  // the deadlines' thread watches this call
    return future;
  }

  /// call_async(...).get().
  Rep call(Req request, const CallOptions& options = {}) {
    return call_async(std::move(request), options).get();
  }

  /// Calls ended so far (final reply or failure). A caller of several
  /// call_async reads it, checks its futures, and when none is ready waits
  /// with wait_settled for whichever ends next, instead of polling them.
  std::uint64_t settled() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return settled_;
  }
  /// Waits up to timeout_s until settled() differs from `seen`.
  void wait_settled(std::uint64_t seen, double timeout_s) const {
    std::unique_lock<std::mutex> lock(mutex_);
    settled_changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return settled_ != seen; });
  }

  ClientStats stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }
  const ServiceTopics& topics() const { return topics_; }
  /// Request readers (workers, and anything else reading the request topic)
  /// matched with this client's request writer: a request written now
  /// reaches each of them.
  int matched_request_readers() const { return writer_.matched(); }
  /// Reply writers matched with this client's reply reader.
  int matched_reply_writers() const { return reader_.matched(); }

 private:
  struct Pending {
    Req request;
    CallOptions options;
    std::promise<Rep> promise;
    std::chrono::steady_clock::time_point started;
    std::chrono::steady_clock::time_point sent_at;
    std::chrono::steady_clock::time_point last_progress;
    std::string target;          // empty: waiting for a worker
    bool accepted = false;
    int attempts = 0;
    std::set<std::string> tried;
    std::set<std::string> stalled;
    /// Worker instance -> the reply writer that accepted the request.
    std::map<std::string, eprosima::fastrtps::rtps::GUID_t> acceptors;
  };

  // Picks the live worker with the fewest of our calls in flight, preferring
  // one not tried yet for this request. Empty when none is live.
  std::string pick_worker_locked(const Pending& p) {
    const auto live = tracker_.live(topics_.service_kind);
    const std::string& preferred = p.options.preferred_instance;
    if (!preferred.empty() && p.tried.count(preferred) == 0 && p.stalled.count(preferred) == 0 &&
        suspects_.count(preferred) == 0) {
      for (const auto& s : live) {
        if (s.instance_id() == preferred) return preferred;
      }
    }
    std::string best;
    std::tuple<bool, bool, bool, int, unsigned, std::size_t> best_key{true, true, true, 0, 0, 0};
    for (std::size_t i = 0; i < live.size(); ++i) {
      const auto& id = live[i].instance_id();
      // Rotate the tie-break so equal workers take turns.
      const std::size_t turn = (i + round_robin_) % live.size();
      std::tuple<bool, bool, bool, int, unsigned, std::size_t> key{p.stalled.count(id) != 0, suspects_.count(id) != 0,
                                                                   p.tried.count(id) != 0, in_flight_[id],
                                                                   live[i].queue_length(), turn};
      if (best.empty() || key < best_key) {
        best = id;
        best_key = key;
      }
    }
    ++round_robin_;
    return best;
  }

  void send_locked(Pending& p, bool same_worker = false) {
    const std::string worker = same_worker ? p.target : pick_worker_locked(p);
    if (!p.target.empty()) in_flight_[p.target]--;
    p.target = worker;
    p.accepted = false;
    if (worker.empty()) return;  // wait for one to appear
    in_flight_[worker]++;
    p.tried.insert(worker);
    p.attempts++;
    write_locked(p);
  }

  void write_locked(Pending& p) {
    p.sent_at = std::chrono::steady_clock::now();
    p.request.header().target_instance(p.target);
    p.request.header().time_stamp_unix_ns(unix_time_ns());
    try {
      writer_.write(p.request);
    } catch (const DdsError&) {
      // Counted as a send that got no acceptance: retried below.
    }
  }

  void settled_locked() {
    ++settled_;
    settled_changed_.notify_all();
  }

  std::string describe_locked() const {
    std::ostringstream out;
    out << "service '" << topics_.service_kind << "' (requests on '" << topics_.request_topic
        << "', replies on '" << topics_.reply_topic << "')";
    return out.str();
  }

  void fail_locked(std::uint64_t id, Pending& p, const std::string& why) {
    if (!p.target.empty()) in_flight_[p.target]--;
    ++stats_.failed_calls;
    p.promise.set_exception(std::make_exception_ptr(ServiceUnavailable(why)));
    pending_.erase(id);
    settled_locked();
  }

  void check_deadlines_locked() {
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::uint64_t> ids;
    for (auto& [id, p] : pending_) ids.push_back(id);
    for (auto id : ids) {
      Pending& p = pending_.at(id);
      const double waited = std::chrono::duration<double>(now - p.started).count();
      if (p.target.empty()) {
        send_locked(p);
        if (p.target.empty() && waited > p.options.discovery_timeout_s) {
          fail_locked(id, p,
                      "no " + describe_locked() + " is running: none announced itself on '" +
                          std::string(kStatusTopic) + "' within " +
                          format_value(p.options.discovery_timeout_s) +
                          " s. Start flexmdo-" + topics_.service_kind +
                          " serve, or check that both sides use the same DDS domain "
                          "(FLEXMDO_DOMAIN_ID) and profile (FLEXMDO_DDS_PROFILES)");
        }
        continue;
      }
      if (waited > p.options.timeout_s) {
        fail_locked(id, p,
                    "no reply from " + describe_locked() + " within " +
                        format_value(p.options.timeout_s) + " s after " +
                        std::to_string(p.attempts) + " attempt(s); last worker " + p.target);
        continue;
      }
      const bool live = tracker_.is_live(p.target);
      const double since_send = std::chrono::duration<double>(now - p.sent_at).count();
      const double since_progress = std::chrono::duration<double>(now - p.last_progress).count();
      if (p.accepted && live && since_progress > p.options.stall_s) {
        ++stats_.stalls;
        p.stalled.insert(p.target);
        suspects_.insert(p.target);  // last choice for every call until it delivers a reply
        std::cerr << "[" << self_.implementation << "] " << topics_.service_kind << " worker " << p.target
                  << " sent no progress on request " << id << " for " << format_value(p.options.stall_s)
                  << " s (stall_s): taken as stalled" << std::endl;
        if (p.attempts >= p.options.max_attempts) {
          fail_locked(id, p,
                      describe_locked() + " did not serve request " + std::to_string(id) + ": " +
                          std::to_string(p.attempts) + " attempt(s), last worker " + p.target +
                          " accepted it and then sent no progress for " + format_value(p.options.stall_s) +
                          " s (stalled)");
          continue;
        }
        ++stats_.resent;
        send_locked(p);  // another worker when there is one
        continue;
      }
      const bool lost = p.accepted && !live;
      const bool unaccepted = !p.accepted && since_send > p.options.accept_timeout_s;
      if (p.accepted && live && since_send > p.options.reply_poll_s) {
        ++stats_.polls;
        write_locked(p);  // same worker, same request id: a lost reply comes again
        continue;
      }
      if (lost || unaccepted) {
        if (p.attempts >= p.options.max_attempts) {
          fail_locked(id, p,
                      describe_locked() + " did not serve request " + std::to_string(id) +
                          ": " + std::to_string(p.attempts) + " attempt(s), last worker " +
                          p.target + (lost ? " disappeared" : " never accepted it"));
          continue;
        }
        ++stats_.resent;
        // A live but slow worker gets the repeat (never computed twice); the
        // last attempt, or a vanished worker, goes to another one.
        send_locked(p, live && !lost && p.attempts + 1 < p.options.max_attempts);
      }
    }
  }

  // Whether `writer` belongs to the participant that announced `instance`.
  bool from_participant_of(const std::string& instance, const eprosima::fastrtps::rtps::GUID_t& writer) const {
    const auto bound = tracker_.participant_of(instance);
    return bound && *bound == writer.guidPrefix;
  }

  void take_reply_locked(Rep& reply, const eprosima::fastrtps::rtps::GUID_t& writer) {
    const auto code = reply.status().code();
    const bool provisional = code == flexmdo::REPLY_ACCEPTED || code == flexmdo::REPLY_PROGRESS;
    auto it = pending_.find(reply.header().request_id());
    if (it == pending_.end()) {
      if (!provisional) ++stats_.duplicate_replies;
      return;
    }
    Pending& p = it->second;
    const std::string& sender = reply.header().sender_instance();
    if (!from_participant_of(sender, writer) || p.tried.count(sender) == 0) {
      ++stats_.rejected_replies;  // not the worker it claims to be, or never asked
      return;
    }
    const auto acceptor = p.acceptors.find(sender);
    if (provisional) {
      if (sender != p.target) return;  // an earlier worker still at it: ignored
      if (acceptor == p.acceptors.end()) {
        p.acceptors.emplace(sender, writer);
      } else if (!(acceptor->second == writer)) {
        ++stats_.rejected_replies;
        return;
      }
      const auto now = std::chrono::steady_clock::now();
      if (!p.accepted) {
        p.accepted = true;
        p.last_progress = now;
        ++stats_.accepted;
      }
      if (code == flexmdo::REPLY_PROGRESS) {
        p.last_progress = now;
        ++stats_.progress;
      }
      return;
    }
    if (acceptor != p.acceptors.end() && !(acceptor->second == writer)) {
      ++stats_.rejected_replies;  // a final reply from another writer than the accepting one
      return;
    }
    if (!p.target.empty()) in_flight_[p.target]--;
    suspects_.erase(sender);
    ++stats_.replies;
    p.promise.set_value(std::move(reply));  // the next take fills a fresh one
    pending_.erase(it);
    settled_locked();
  }

  // A status sample came: a call that waits for a worker goes out now (a
  // study's first call to each service) rather than at the next deadline check.
  void send_waiting() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, p] : pending_) {
      if (p.target.empty()) send_locked(p);
    }
  }

  // On the DDS thread that received them: every reply that came, handed to
  // its caller's future at once (the caller wakes in one thread hop).
  void take_replies() {
    Rep reply;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_.take_now(reply, info)) {
      if (!info.valid_data || reply.header().target_instance() != self_.instance_id) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      take_reply_locked(reply, info.sample_identity.writer_guid());
    }
  }

  // The deadlines of every call: resends, polls, stalls and failures, every
  // 20 ms while calls are out; with none, asleep until one is made.
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      if (pending_.empty()) {
        run_idle_ = true;
        stop_changed_.wait(lock, [this] { return stop_ || !pending_.empty(); });
        run_idle_ = false;
      } else {
        stop_changed_.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop_.load(); });
      }
      check_deadlines_locked();
    }
  }

  ServiceTopics topics_;
  Identity self_;
  StatusTracker& tracker_;
  Writer<ReqPS> writer_;
  mutable std::mutex mutex_;
  mutable std::condition_variable settled_changed_;
  std::condition_variable stop_changed_;
  bool run_idle_ = false;  // the deadlines' thread sleeps until a call is made
  std::uint64_t settled_ = 0;
  std::map<std::uint64_t, Pending> pending_;
  std::map<std::string, int> in_flight_;
  std::set<std::string> suspects_;  // workers that stalled a call and have not delivered since
  std::uint64_t id_base_ = 0;
  std::uint64_t counter_ = 0;
  std::size_t round_robin_ = 0;
  ClientStats stats_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::uint64_t watch_ = 0;
  // Last: destroyed first, so no reply callback runs into a member already gone.
  Reader<RepPS> reader_;
};

struct ServerOptions {
  /// Final replies kept to answer repeated requests without recomputing, >= 1.
  std::size_t reply_cache_size = 64;
  /// How often the loops check for shutdown [s], > 0.
  double poll_s = 0.05;
  /// REPLY_ACCEPTED goes out only for a request still queued or running this
  /// long after it came [s], in [0, 0.5]; 0: at once. A final reply sooner is
  /// the acceptance, so a short request costs one message (and its
  /// acknowledgement) fewer each way. Keep it well below the clients'
  /// CallOptions::accept_timeout_s (1 s): a client that has heard nothing by
  /// then sends the request again, which is accepted at once.
  double accept_delay_s = 0.05;
  /// REPLY_PROGRESS to the client of every queued or running request this
  /// often [s], > 0 (clients take a worker silent for CallOptions::stall_s,
  /// default 10 s, as stalled).
  double progress_period_s = 1.0;
  /// A request still running this long after its handler started: the
  /// handler is taken as stuck; the worker sends no more progress, takes no
  /// new request and announces SERVICE_STALLED until the handler returns [s], > 0.
  double handler_deadline_s = 3600.0;
  /// Requests computed at once, each on a serving thread of its own, in
  /// [1, 64]. 1 (in arrival order) for a service whose handler keeps the
  /// cores busy itself; more for one that mostly waits on other services,
  /// such as the section sizer on its panel sizers, so that one client's
  /// request does not queue behind another's. The handler must then be safe
  /// to call from several threads at once.
  int concurrent_requests = 1;
};

void validate(const ServerOptions& options);

/// Serves requests of one service kind. The request reader's callback (on
/// the DDS receive thread) queues each request meant for this instance; a
/// timer thread answers REPLY_ACCEPTED if it is still queued or running
/// accept_delay_s later, and sends the progress messages; the
/// serving threads (the caller of serve and concurrent_requests - 1 more)
/// take the queue in arrival order, each computing one reply at a time.
/// Every request gets an answer, errors included, and serving goes on.
/// Runs a handler and sets the reply's status from how it ended: REPLY_OK;
/// InvalidInput -> REPLY_INVALID_REQUEST, Infeasible -> REPLY_INFEASIBLE
/// (the handler's payload kept: the feasible part of a design is the
/// evidence the caller needs), any other exception -> REPLY_FAILED (payload
/// cleared). What a ServiceServer does, and an in-process caller too.
template <class Handler, class Req, class Rep>
void answer(const Handler& handler, const Req& request, Rep& reply) {
  try {
    handler(request, reply);
    reply.status().code(flexmdo::REPLY_OK);
  } catch (const InvalidInput& e) {
    reply = Rep();
    reply.status().code(flexmdo::REPLY_INVALID_REQUEST);
    reply.status().message(e.what());
  } catch (const Infeasible& e) {
    reply.status().code(flexmdo::REPLY_INFEASIBLE);
    reply.status().message(e.what());
  } catch (const std::exception& e) {
    reply = Rep();
    reply.status().code(flexmdo::REPLY_FAILED);
    reply.status().message(std::string("the service failed: ") + e.what());
  }
}

template <class ReqPS, class RepPS>
class ServiceServer {
 public:
  using Req = typename ReqPS::type;
  using Rep = typename RepPS::type;
  /// Fills the reply's payload from a request. Throws flexmdo::InvalidInput
  /// for a bad request (answered REPLY_INVALID_REQUEST with its message),
  /// flexmdo::Infeasible (REPLY_INFEASIBLE, keeping what the handler already
  /// filled in); anything else is REPLY_FAILED with an empty payload.
  using Handler = std::function<void(const Req&, Rep&)>;

  ServiceServer(Participant& participant, ServiceTopics topics, StatusPublisher& status,
                ServerOptions options = {})
      : topics_(std::move(topics)),
        status_(status),
        options_(options),
        writer_(participant, topics_.reply_topic, profile::kRequestWriter),
        reader_(participant, topics_.request_topic, profile::kRequestReader) {
    validate(options_);
    reader_.listen([this] { take_requests(); });
  }

  /// Serves until should_stop() returns true (checked every poll_s, by the
  /// calling thread only).
  void serve(const Handler& handler, const std::function<bool()>& should_stop) {
    std::atomic<bool> stop_timer{false};
    std::atomic<bool> stopping{false};
    std::thread timer([&] { timer_loop(stop_timer); });
    status_.set_state(flexmdo::SERVICE_IDLE);
    const std::function<bool()> stop_serving = [&] { return stopping.load(); };
    std::vector<std::thread> more;
    for (int i = 1; i < options_.concurrent_requests; ++i) {
      more.emplace_back([&] {
        while (!stopping) serve_one(handler, stop_serving, &stopping);
      });
    }
    while (!should_stop()) serve_one(handler, should_stop, nullptr);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping = true;
    }
    queued_.notify_all();
    for (auto& t : more) t.join();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_timer = true;
    }
    timer_wake_.notify_all();
    timer.join();
  }

  std::uint64_t served() const { return served_; }

 private:
  using Key = std::pair<std::string, std::uint64_t>;
  using Clock = std::chrono::steady_clock;

  // Waits for a queued request and, when one comes, computes and answers
  // it. The calling thread of serve polls should_stop (a signal's flag)
  // every poll_s; the others (stop_flag) sleep until a request or the stop.
  void serve_one(const Handler& handler, const std::function<bool()>& stopping,
                 const std::atomic<bool>* stop_flag) {
    Req request;
    std::multiset<Clock::time_point>::iterator started;
    std::optional<Rep> acceptance;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (stop_flag != nullptr) {
        queued_.wait(lock, [&] { return !queue_.empty() || stop_flag->load(); });
        if (queue_.empty()) return;
      } else if (!queued_.wait_for(lock, seconds(options_.poll_s), [&] { return !queue_.empty(); })) {
        return;
      }
      request = std::move(queue_.front());
      queue_.pop_front();
      started = running_since_.insert(Clock::now());
      // A worker stalled by another of its handlers stays SERVICE_STALLED.
      if (!stalled_) status_.set_state(flexmdo::SERVICE_BUSY);
      // An acceptance not yet written (accept_delay_s 0) goes out before the
      // work starts, from here, so that it never follows the final reply.
      const auto& h = request.header();
      const auto own = std::find_if(outbox_.begin(), outbox_.end(), [&](const Rep& m) {
        return m.status().code() == flexmdo::REPLY_ACCEPTED && m.header().request_id() == h.request_id() &&
               m.header().target_instance() == h.sender_instance();
      });
      if (own != outbox_.end()) {
        acceptance = std::move(*own);
        outbox_.erase(own);
      }
    }
    if (acceptance) write_quietly(*acceptance);
    Rep reply = compute(handler, request);
    {
      // An acceptance the timer thread took to write goes out first.
      std::unique_lock<std::mutex> lock(mutex_);
      const Key key{request.header().sender_instance(), request.header().request_id()};
      accepted_.wait(lock, [&] { return accepting_.count(key) == 0; });
    }
    write_final(reply, stopping);
    served_++;
    status_.count_request(reply.status().code() != flexmdo::REPLY_OK);
    std::lock_guard<std::mutex> lock(mutex_);
    running_since_.erase(started);
    if (stalled_ && !overdue_locked(Clock::now())) {
      stalled_ = false;
      std::cerr << "[" << status_.identity().implementation << "] request " << request.header().request_id()
                << " ended after its handler deadline; taking work again" << std::endl;
    }
    const Key key{request.header().sender_instance(), request.header().request_id()};
    in_progress_.erase(key);
    cache_.emplace_back(key, std::move(reply));
    while (cache_.size() > options_.reply_cache_size) cache_.pop_front();
    status_.set_queue_length(static_cast<unsigned>(queue_.size() + running_since_.size()));
    if (!stalled_) {
      status_.set_state(queue_.empty() && running_since_.empty() ? flexmdo::SERVICE_IDLE : flexmdo::SERVICE_BUSY);
    }
  }

  // Whether a handler has been running for longer than handler_deadline_s.
  bool overdue_locked(Clock::time_point now) const {
    return !running_since_.empty() && now - *running_since_.begin() > seconds(options_.handler_deadline_s);
  }

  // On the DDS thread that received them: each request meant for this
  // instance is queued (a serving thread wakes in one hop); a repeat is
  // answered from the reply cache or accepted again. Nothing is written
  // here: answers go out from the timer thread (timer_loop).
  void take_requests() {
    Req request;
    eprosima::fastdds::dds::SampleInfo info;
    const std::string& me = status_.identity().instance_id;
    bool queued = false, outgoing = false;  // a serving thread to wake; the timer thread to wake
    while (reader_.take_now(request, info)) {
      if (!info.valid_data) continue;
      const auto& h = request.header();
      if (!h.target_instance().empty() && h.target_instance() != me) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      const Key key{h.sender_instance(), h.request_id()};
      const Rep* cached = nullptr;
      for (const auto& [k, rep] : cache_) {
        if (k == key) cached = &rep;
      }
      if (cached != nullptr) {  // answered already: the reply was lost, send it again
        outbox_.push_back(*cached);
        outgoing = true;
        continue;
      }
      const bool repeat = in_progress_.count(key) != 0;
      if (stalled_ && !repeat) continue;  // a stuck worker takes no new work
      if (repeat) {  // repeated while queued or running: accepted at once
        outbox_.push_back(provisional(h, flexmdo::REPLY_ACCEPTED));
        outgoing = true;
        continue;
      }
      if (options_.accept_delay_s > 0) {
        accept_due_.emplace_back(Clock::now() + seconds(options_.accept_delay_s), key);
      } else {
        outbox_.push_back(provisional(h, flexmdo::REPLY_ACCEPTED));
        outgoing = true;
      }
      in_progress_.emplace(key, h);
      queue_.push_back(std::move(request));  // the next take fills a fresh one
      status_.set_queue_length(static_cast<unsigned>(queue_.size() + running_since_.size()));
      queued = true;
      outgoing = outgoing || timer_idle_;  // the timer then watches this request
    }
    if (queued) queued_.notify_one();
    if (outgoing) timer_wake_.notify_one();
  }

  // Writes what the request callback left to send, the acceptances as they fall due
  // and the progress of every request queued or running; watches the
  // handler deadline.
  void timer_loop(const std::atomic<bool>& stop) {
    auto last_progress = std::chrono::steady_clock::now();
    std::vector<Rep> out;
    while (!stop) {
      out.clear();
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (in_progress_.empty() && accept_due_.empty() && outbox_.empty() && running_since_.empty()) {
          // Nothing queued or running: asleep until a request comes.
          timer_idle_ = true;
          timer_wake_.wait(lock, [&] { return !in_progress_.empty() || !outbox_.empty() || stop; });
          timer_idle_ = false;
        }
        auto wake_at = Clock::now() + seconds(options_.poll_s);
        if (!accept_due_.empty()) wake_at = std::min(wake_at, accept_due_.front().first);
        timer_wake_.wait_until(lock, wake_at, [&] { return !outbox_.empty() || stop; });
        const auto now = Clock::now();
        for (auto& m : outbox_) {
          if (m.status().code() == flexmdo::REPLY_ACCEPTED) {
            accepting_.insert({m.header().target_instance(), m.header().request_id()});
          }
          out.push_back(std::move(m));
        }
        outbox_.clear();
        // Acceptances due: of the requests still queued or running.
        while (!accept_due_.empty() && accept_due_.front().first <= now) {
          const auto at = in_progress_.find(accept_due_.front().second);
          if (at != in_progress_.end()) out.push_back(provisional(at->second, flexmdo::REPLY_ACCEPTED));
          accept_due_.pop_front();
        }
        if (!stalled_ && overdue_locked(now)) {
          stalled_ = true;
          status_.set_state(flexmdo::SERVICE_STALLED);
          std::cerr << "[" << status_.identity().implementation << "] a request has run for longer than the "
                    << "handler deadline of " << format_value(options_.handler_deadline_s)
                    << " s: announcing SERVICE_STALLED, no more progress or new work until it ends" << std::endl;
        }
        if (!stalled_ && now - last_progress >= seconds(options_.progress_period_s)) {
          last_progress = now;
          for (const auto& [k, header] : in_progress_) out.push_back(provisional(header, flexmdo::REPLY_PROGRESS));
        }
      }
      for (const auto& m : out) write_quietly(m);
      if (!out.empty()) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& m : out) accepting_.erase({m.header().target_instance(), m.header().request_id()});
        accepted_.notify_all();
      }
    }
  }

  Rep compute(const Handler& handler, const Req& request) {
    Rep reply;
    answer(handler, request, reply);
    fill_header(request.header(), reply);
    if (reply.status().code() != flexmdo::REPLY_OK) {
      std::cerr << "[" << status_.identity().implementation << "] request "
                << request.header().request_id() << " from " << request.header().sender_instance()
                << ": " << reply.status().message() << std::endl;
    }
    return reply;
  }

  void fill_header(const flexmdo::Header& request, Rep& reply) const {
    const auto& id = status_.identity();
    auto& h = reply.header();
    h.study_id(request.study_id());
    h.outer_iteration(request.outer_iteration());
    h.request_id(request.request_id());
    h.sender_service(id.service_kind);
    h.sender_implementation(id.implementation);
    h.sender_instance(id.instance_id);
    h.target_instance(request.sender_instance());
    h.time_stamp_unix_ns(unix_time_ns());
  }

  // An acceptance or a progress message for a request.
  Rep provisional(const flexmdo::Header& request, flexmdo::ReplyCode code) const {
    Rep r;
    fill_header(request, r);
    r.status().code(code);
    return r;
  }

  void write_quietly(const Rep& reply) {
    try {
      writer_.write(reply);
    } catch (const DdsError& e) {
      std::cerr << "[" << status_.identity().implementation << "] " << e.what() << std::endl;
    }
  }

  // A final reply is retried while the history is full (readers slow to
  // acknowledge); a client that still misses it asks again (reply_poll_s).
  void write_final(const Rep& reply, const std::function<bool()>& should_stop) {
    for (int attempt = 0; attempt < 12 && !should_stop(); ++attempt) {
      try {
        writer_.write(reply);
        return;
      } catch (const DdsError& e) {
        std::cerr << "[" << status_.identity().implementation << "] " << e.what()
                  << "; retrying" << std::endl;
      }
    }
  }

  ServiceTopics topics_;
  StatusPublisher& status_;
  ServerOptions options_;
  Writer<RepPS> writer_;
  std::mutex mutex_;
  std::condition_variable queued_;
  std::condition_variable timer_wake_;
  bool timer_idle_ = false;  // the timer thread sleeps until a request comes
  std::vector<Rep> outbox_;  // answers the request callback left for the timer thread to write
  std::set<Key> accepting_;  // requests whose acceptance the timer thread is writing
  std::condition_variable accepted_;
  std::deque<Req> queue_;
  std::map<Key, flexmdo::Header> in_progress_;  // queued or running, with the request's header
  std::deque<std::pair<Clock::time_point, Key>> accept_due_;  // when each new request's acceptance is due, in order
  std::multiset<Clock::time_point> running_since_;  // when each running handler started
  bool stalled_ = false;
  std::deque<std::pair<Key, Rep>> cache_;
  std::atomic<std::uint64_t> served_{0};
  // Last: destroyed first, so no request callback runs into a member already gone.
  Reader<ReqPS> reader_;
};

/// The client side of a command such as `flexmdo-loads request`: its own
/// participant, status tracker and request client of one service kind.
template <class ReqPS, class RepPS>
class ServiceClient {
 public:
  ServiceClient(const ParticipantOptions& options, const std::string& service_kind, const std::string& client_kind,
                const std::string& implementation)
      : participant_(options),
        tracker_(participant_),
        client_(participant_, service_topics(service_kind), make_identity(client_kind, implementation), tracker_) {}

  /// One call: every attempt within timeout_s; no worker of the service
  /// within discovery_timeout_s is ServiceUnavailable.
  typename RepPS::type call(typename ReqPS::type request, double timeout_s, double discovery_timeout_s) {
    CallOptions options;
    options.timeout_s = timeout_s;
    options.discovery_timeout_s = discovery_timeout_s;
    return client_.call(std::move(request), options);
  }

 private:
  Participant participant_;
  StatusTracker tracker_;
  RequestClient<ReqPS, RepPS> client_;
};

}  // namespace flexmdo::dds
