#include "disciplines.hpp"

#include "loads_node.hpp"
#include "section_node.hpp"

#include "flexmdo/dds/entities.hpp"
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"

#include <chrono>
#include <future>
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

  SectionDesign sections(const SectionRequest& request) override {
    return serve_in_process<SectionRequest, SectionDesign>(
        request, "section-sizer", "flexmdo-section-sizer", [this](const auto& req, auto& rep) {
          section::handle_request(
              req, rep,
              [this](domain::PanelConcept concept, double safety_factor) {
                return panel::batch_sizer(concept, safety_factor, options_.threads);
              },
              [&](const section::SectionResult& s) {
                if (listener_) listener_(s.index, section::progress_phase(s));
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
  void on_section(SectionListener listener) override { listener_ = std::move(listener); }

 private:
  InProcessOptions options_;
  SectionListener listener_;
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

  SectionDesign sections(const SectionRequest& request) override {
    auto reply = sections_.call_async(request, call(options_.section_timeout_s));
    // The section sizer publishes a progress sample per section designed.
    auto drain = [&] {
      while (auto p = progress_reader_.take_data(0.0)) {
        // Only the sizer's own samples (section::progress_phase), not the
        // orchestrator's (same topic and key).
        if (listener_ && p->discipline() == "section-sizer" && p->phase().rfind("section ", 0) == 0 &&
            p->study_id() == request.header().study_id() &&
            p->outer_iteration() == request.header().outer_iteration()) {
          listener_(static_cast<int>(p->sections_done()), p->phase());
        }
      }
    };
    while (reply.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) drain();
    auto design = reply.get();
    // The last samples may arrive just after the reply (another writer).
    for (int i = 0; i < 5; ++i) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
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
  void on_section(SectionListener listener) override { listener_ = std::move(listener); }

 private:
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
  SectionListener listener_;
};

}  // namespace

std::unique_ptr<Disciplines> in_process_disciplines(const InProcessOptions& options) {
  return std::make_unique<InProcess>(options);
}

std::unique_ptr<Disciplines> dds_disciplines(const DdsDisciplineOptions& options) {
  return std::make_unique<OverDds>(options);
}

}  // namespace flexmdo::orchestrator
