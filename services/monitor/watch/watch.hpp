#pragma once
// What a watcher of a running flexmdo system shows (flexmdo-monitor's lines
// and flexmdo-dashboard's page alike): the state samples as JSON, and one
// formatting of each quantity, so both views print the same numbers for the
// same sample (docs/dashboard.md, "Same numbers everywhere").
#include "orchestratorPubSubTypes.h"
#include "statusPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>

namespace flexmdo::watch {

// ---- one formatting of each quantity ----
std::string force_text(double value_N);          ///< "54.93 kN": kN, 4 significant digits
std::string moment_text(double value_N_m);       ///< "208.6 kN m": kN m, 4 significant digits
std::string mass_text(double value_kg);          ///< "79.46 kg"
std::string frequency_text(double value_hz);     ///< "5.367 Hz"
std::string length_text(double value_m);         ///< "0.259 m"
std::string seconds_text(double value_s);        ///< "12.3 s"
std::string change_text(double relative);        ///< "2.47e-02"
/// A load by its key (domain::kLoadKey: ..._N a force, ..._N_m a moment).
std::string load_text(const std::string& key, double value);
/// The gust that set an extreme: "H 9 m up at 0.42 s".
std::string gust_text(double gradient_m, double sign, double time_s);

// ---- samples as JSON ----
const char* state_name(flexmdo::ServiceState s);
nlohmann::json to_json(const flexmdo::ServiceStatus& s);
nlohmann::json to_json(const flexmdo::StudyProgress& p);
nlohmann::json to_json(const flexmdo::StudySummary& s);

/// The progress line of a StudyProgress (as JSON): "study 'x' iteration 2:
/// section-sizer, stiffened: section 3 ... (3 sections) at 12.0 s" (the
/// iteration as the sample numbers it, from 0; none on the final sample).
std::string progress_text(const nlohmann::json& progress);

/// The root of each component of a load set (loads::to_json of a LoadSet):
/// its 1 g loads and, per load quantity, the envelope's maximum and minimum
/// there with the gust that set each; every number with its text.
/// [{beam, role, station_m, static: {key: {value, text}}, max: {key: {value,
/// text, gust_gradient_m, gust_sign, time_s, gust}}, min: {...}}]
nlohmann::json root_loads(const nlohmann::json& load_set);

/// The monitor's lines for a load set (its header and one line per component root).
std::string load_set_text(const nlohmann::json& load_set);

}  // namespace flexmdo::watch
