#pragma once
// The loads service's node: the request handler and the files of an
// offline analysis (the IDL translators are flexmdo::translate's). The service main wires these to DDS.
//   reads:  flexmdo/loads/request (LoadsRequest)
//   writes: flexmdo/loads/reply (LoadsReply), flexmdo/loads/load_set (LoadSet),
//           flexmdo/status (ServiceStatus)
#include "flexmdo/loads/analysis.hpp"

#include "loadsPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>

namespace flexmdo::loads {

/// The reply's payload: the load set, and the dynamic root histories of the
/// aft fuselage for the gust cases that define its root envelope (each
/// decimated to at most 1000 samples).
void fill_reply(const Aircraft& aircraft, const AnalysisResult& result, const std::string& study_id,
                int outer_iteration, flexmdo::LoadsReply& reply);

/// The one handler of a LoadsRequest, for `flexmdo-loads serve` and the
/// orchestrator's in-process transport alike: translate, analyse (gust
/// cases on `threads` threads), fill the reply. Throws InvalidInput naming
/// the member for a bad request.
void handle_request(const flexmdo::LoadsRequest& request, flexmdo::LoadsReply& reply, int threads);

/// A load set (as received over DDS) as JSON.
nlohmann::json to_json(const flexmdo::LoadSet& set);

/// loads.json: trim, frequencies, stability, per component the stations,
/// static loads and envelopes with correlated loads, CVODE statistics.
nlohmann::json to_json(const Aircraft& aircraft, const AnalysisResult& result);

/// Writes DIR/loads.json, DIR/static_loads.csv, DIR/envelope.csv and
/// DIR/root_histories.csv; with export_state_space also the linear model in
/// Matrix Market (A, A_closed, B_control, B_gust, C_loads, gain) with labels.
void write_outputs(const std::string& dir, const Aircraft& aircraft, const AnalysisResult& result,
                   bool export_state_space);

}  // namespace flexmdo::loads
