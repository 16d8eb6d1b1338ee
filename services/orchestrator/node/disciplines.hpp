#pragma once
// The disciplines as the orchestrator's loop sees them: one interface, two
// transports. Over DDS each call is a request to a live worker of the
// service (picked from flexmdo/status); in-process each call runs the same
// node functions the services' serve handlers run, so both transports give
// the same replies.
#include "condensation_node.hpp"

#include "flexmdo/dds/participant.hpp"

#include "condensationPubSubTypes.h"
#include "loadsPubSubTypes.h"
#include "orchestratorPubSubTypes.h"
#include "sectionPubSubTypes.h"
#include "statusPubSubTypes.h"

#include <functional>
#include <memory>
#include <string>

namespace flexmdo::orchestrator {

class Disciplines {
 public:
  virtual ~Disciplines() = default;
  /// "dds" or "in-process".
  virtual std::string transport() const = 0;
  /// Each returns the reply with its status: REPLY_OK, REPLY_INFEASIBLE,
  /// REPLY_INVALID_REQUEST or REPLY_FAILED with the service's message;
  /// throws dds::ServiceUnavailable when nobody served the request.
  virtual flexmdo::LoadsReply loads(const flexmdo::LoadsRequest& request) = 0;
  /// Called while sections() runs, as each section is designed: how many
  /// are done and section::progress_phase of the last one. It may be called
  /// from another thread than the caller's (over DDS).
  using SectionListener = std::function<void(int sections_done, const std::string& phase)>;
  /// Safe to call from several threads at once (one per concept, each with
  /// its own listener), as are loads() and condense().
  virtual flexmdo::SectionDesign sections(const flexmdo::SectionRequest& request, const SectionListener& listener) = 0;
  virtual flexmdo::CondensationReply condense(const flexmdo::CondensationRequest& request) = 0;
  /// Publishes the study's progress (DDS: on flexmdo/study/progress).
  virtual void progress(const flexmdo::StudyProgress& progress) = 0;
  /// Publishes the study's history so far (DDS: on flexmdo/study/summary;
  /// in-process: nowhere).
  virtual void summary(const flexmdo::StudySummary& summary) = 0;
};

struct InProcessOptions {
  int threads = 2;  ///< panel sizing and gust cases in parallel
  condensation::Implementation condensation = condensation::Implementation::Shell;
};
std::unique_ptr<Disciplines> in_process_disciplines(const InProcessOptions& options);

struct DdsDisciplineOptions {
  dds::ParticipantOptions participant;
  double discovery_timeout_s = 30;      ///< wait this long for a worker of a service before failing
  double loads_timeout_s = 900;         ///< one loads analysis at most
  double section_timeout_s = 3600;      ///< one concept's section loop at most
  double condensation_timeout_s = 900;
  /// A worker that accepted a request and then sent no progress this long is
  /// stalled; the request goes to another worker [s].
  double stall_s = 10;
};
std::unique_ptr<Disciplines> dds_disciplines(const DdsDisciplineOptions& options);

}  // namespace flexmdo::orchestrator
