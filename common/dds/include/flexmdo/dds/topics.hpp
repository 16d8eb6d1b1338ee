#pragma once
// Topic names of flexmdo (the table with types and QoS is docs/topics.md).
#include <string>

namespace flexmdo::dds {

inline constexpr const char* kStatusTopic = "flexmdo/status";
inline constexpr const char* kStudyProgressTopic = "flexmdo/study/progress";
inline constexpr const char* kStudySummaryTopic = "flexmdo/study/summary";
inline constexpr const char* kLoadSetTopic = "flexmdo/loads/load_set";
inline constexpr const char* kMatrixSnapshotTopic = "flexmdo/diagnostics/matrix_snapshot";

/// The request and reply topics of one service kind.
struct ServiceTopics {
  std::string service_kind;   ///< loads, panel-sizer, section-sizer, condensation, echo
  std::string request_topic;
  std::string reply_topic;
};

/// flexmdo/<kind>/request and flexmdo/<kind>/reply.
inline ServiceTopics service_topics(const std::string& kind) {
  return {kind, "flexmdo/" + kind + "/request", "flexmdo/" + kind + "/reply"};
}

}  // namespace flexmdo::dds
