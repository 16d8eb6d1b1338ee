#include "disciplines.hpp"

#include "loads_node.hpp"
#include "section_node.hpp"

#include "flexmdo/dds/entities.hpp"
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/translate/idl.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <list>
#include <mutex>
#include <thread>
#include <unistd.h>

namespace flexmdo::orchestrator {

namespace {

// The answer a ServiceServer gives (dds::answer), with a header naming
// who served it.
template <class Req, class Rep, class Handler>
Rep serve_in_process(const Req& request, const char* service, const std::string& implementation, Handler&& handler) {
  Rep reply;
  dds::answer(handler, request, reply);
  auto& h = reply.header();
  h.study_id(request.header().study_id());
  h.outer_iteration(request.header().outer_iteration());
  h.sender_service(service);
  h.sender_implementation(implementation);
  h.sender_instance("in-process/" + std::to_string(::getpid()));
  h.time_stamp_unix_ns(unix_time_ns());
  return reply;
}

class InProcess final : public Disciplines {
 public:
  explicit InProcess(const InProcessOptions& o) : options_(o) {}
  std::string transport() const override { return "in-process"; }

  LoadsReply loads(const LoadsRequest& request) override {
    return serve_in_process<LoadsRequest, LoadsReply>(request, "loads", "flexmdo-loads", [this](const auto& req, auto& rep) {
      loads::handle_request(req, rep, options_.threads);
    });
  }

  SectionDesign sections(const SectionRequest& request, const SectionListener& listener) override {
    return serve_in_process<SectionRequest, SectionDesign>(
        request, "section-sizer", "flexmdo-section-sizer", [&](const auto& req, auto& rep) {
          section::handle_request(
              req, rep,
              [this](domain::PanelConcept concept, double safety_factor) {
                return panel::batch_sizer(concept, safety_factor, options_.threads);
              },
              [&](const section::SectionResult& s) {
                if (listener) listener(s.index, section::progress_phase(s));
              });
        });
  }

  CondensationReply condense(const CondensationRequest& request) override {
    return serve_in_process<CondensationRequest, CondensationReply>(
        request, "condensation", condensation::implementation_name(options_.condensation),
        [this](const auto& req, auto& rep) { condensation::condense(req, options_.condensation, rep); });
  }

  void progress(const StudyProgress&) override {}
  void summary(const StudySummary&) override {}

 private:
  InProcessOptions options_;
};

class OverDds final : public Disciplines {
 public:
  explicit OverDds(const DdsDisciplineOptions& o)
      : options_(o),
        participant_(o.participant),
        tracker_(participant_),
        self_(dds::make_identity("orchestrator", "flexmdo-orchestrator")),
        loads_(participant_, dds::service_topics("loads"), self_, tracker_),
        sections_(participant_, dds::service_topics("section-sizer"), self_, tracker_),
        condensation_(participant_, dds::service_topics("condensation"), self_, tracker_),
        progress_writer_(participant_, dds::kStudyProgressTopic, dds::profile::kStateWriter),
        progress_reader_(participant_, dds::kStudyProgressTopic, dds::profile::kStateReader),
        summary_writer_(participant_, dds::kStudySummaryTopic, dds::profile::kStateWriter) {}

  std::string transport() const override { return "dds"; }

  LoadsReply loads(const LoadsRequest& request) override { return loads_.call(request, call(options_.loads_timeout_s)); }

  SectionDesign sections(const SectionRequest& request, const SectionListener& listener) override {
    // The section sizer publishes a progress sample per section designed,
    // its phase "<concept>: section N: ..." (section::progress_phase). Every
    // call in flight takes the samples of every other (one reader), so each
    // goes to the listener of its concept and outer iteration.
    const std::string concept = domain::concept_name(translate::from_idl(request.concept(), "SectionRequest.concept"));
    const Route route{request.header().study_id(), request.header().outer_iteration(), concept, listener};
    std::list<Route>::iterator mine;
    {
      std::lock_guard<std::mutex> lock(routes_mutex_);
      mine = routes_.insert(routes_.end(), route);
    }
    struct Unroute {
      OverDds& self;
      std::list<Route>::iterator mine;
      ~Unroute() {
        std::lock_guard<std::mutex> lock(self.routes_mutex_);
        self.routes_.erase(mine);
      }
    } unroute{*this, mine};
    auto reply = sections_.call_async(request, call(options_.section_timeout_s));
    while (reply.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) drain_progress();
    auto design = reply.get();
    // The last samples may arrive just after the reply (another writer, an
    // asynchronous one): drained until the last section's has come, 50 ms
    // at most (a sizer that publishes no progress costs those 50 ms).
    const int last = static_cast<int>(design.sections().size());
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    while (true) {
      drain_progress();
      {
        std::lock_guard<std::mutex> lock(routes_mutex_);
        if (mine->sections_seen >= last) break;
      }
      if (std::chrono::steady_clock::now() >= until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return design;
  }

  CondensationReply condense(const CondensationRequest& request) override {
    return condensation_.call(request, call(options_.condensation_timeout_s));
  }

  void progress(const StudyProgress& p) override {
    try {
      progress_writer_.write(p);
    } catch (const dds::DdsError&) {
      // Progress is for monitors; a full history never stops the study.
    }
  }
  void summary(const StudySummary& s) override {
    try {
      summary_writer_.write(s);
    } catch (const dds::DdsError&) {
      // Like progress: for dashboards; never stops the study.
    }
  }

 private:
  // A sections() call in flight: whose per-section samples go to `listener`.
  struct Route {
    std::string study_id;
    int outer_iteration = 0;
    std::string concept;
    SectionListener listener;
    int sections_seen = 0;  ///< the highest sections_done delivered to the listener
  };

  // The section sizer's samples taken so far, each to the listener of its
  // study, iteration and concept. A sample without a concept (a sizer that
  // writes "section N: ..." alone) goes to the one call of its study and
  // iteration, when there is one.
  // Under routes_mutex_ throughout, listeners' calls included: a route is
  // erased (its caller's listener gone) only between drains.
  void drain_progress() {
    std::lock_guard<std::mutex> lock(routes_mutex_);
    while (auto p = progress_reader_.take_data(0.0)) {
      // Only the sizer's own samples, not the orchestrator's (same topic and key).
      if (p->discipline() != "section-sizer") continue;
      const std::string& phase = p->phase();
      std::string concept, text = phase;
      const auto colon = phase.find(": section ");
      if (colon != std::string::npos) {
        concept = phase.substr(0, colon);
        text = phase.substr(colon + 2);
      } else if (phase.rfind("section ", 0) != 0) {
        continue;
      }
      Route* to = nullptr;
      int matches = 0;
      for (Route& r : routes_) {
        if (r.study_id != p->study_id() || r.outer_iteration != p->outer_iteration()) continue;
        if (!concept.empty() && r.concept != concept) continue;
        ++matches;
        to = &r;
      }
      if (matches != 1) continue;
      to->sections_seen = std::max(to->sections_seen, static_cast<int>(p->sections_done()));
      if (to->listener) to->listener(static_cast<int>(p->sections_done()), text);
    }
  }

  dds::CallOptions call(double timeout_s) const {
    dds::CallOptions c;
    c.timeout_s = timeout_s;
    c.discovery_timeout_s = options_.discovery_timeout_s;
    c.stall_s = options_.stall_s;
    return c;
  }

  DdsDisciplineOptions options_;
  dds::Participant participant_;
  dds::StatusTracker tracker_;
  dds::Identity self_;
  dds::RequestClient<LoadsRequestPubSubType, LoadsReplyPubSubType> loads_;
  dds::RequestClient<SectionRequestPubSubType, SectionDesignPubSubType> sections_;
  dds::RequestClient<CondensationRequestPubSubType, CondensationReplyPubSubType> condensation_;
  dds::Writer<StudyProgressPubSubType> progress_writer_;
  dds::Reader<StudyProgressPubSubType> progress_reader_;
  dds::Writer<StudySummaryPubSubType> summary_writer_;
  std::mutex routes_mutex_;  // routes_, and one drain at a time
  std::list<Route> routes_;
};

}  // namespace

std::unique_ptr<Disciplines> in_process_disciplines(const InProcessOptions& options) {
  return std::make_unique<InProcess>(options);
}

std::unique_ptr<Disciplines> dds_disciplines(const DdsDisciplineOptions& options) {
  return std::make_unique<OverDds>(options);
}

}  // namespace flexmdo::orchestrator
