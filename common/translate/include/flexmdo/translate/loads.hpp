#pragma once
// loads.idl: the loads discipline's request (the aircraft) and load set.
// One to_idl / from_idl per type, as for the shared types (idl.hpp); the
// field-by-field tests are services/loads/node/tests.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/translate/idl.hpp"

#include "loadsPubSubTypes.h"

#include <string>

namespace flexmdo::translate {

flexmdo::BeamRole to_idl(loads::BeamRole role);
loads::BeamRole from_idl(flexmdo::BeamRole role, const std::string& where = "BeamRole");
/// The request that carries an aircraft (what a client sends).
flexmdo::LoadsRequest to_idl(const loads::Aircraft& aircraft);
/// The aircraft of a request; throws InvalidInput prefixed "LoadsRequest: "
/// naming the member, value and allowed range (the aircraft is validated,
/// an override against the beam's stations).
loads::Aircraft from_idl(const flexmdo::LoadsRequest& request);
/// The load set of an analysis (the live topic and the reply).
flexmdo::LoadSet to_idl(const loads::Aircraft& aircraft, const loads::AnalysisResult& result,
                        const std::string& study_id, int outer_iteration);

}  // namespace flexmdo::translate
