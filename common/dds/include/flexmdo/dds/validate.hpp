#pragma once
// Checks of IDL samples shared by several services (translators call them
// before a core sees the data). Each throws flexmdo::InvalidInput naming the
// member, the value and the rule.
#include "structuralPubSubTypes.h"

#include <string>

namespace flexmdo::dds {

/// Largest condensed matrix accepted on the wire (rows = columns).
inline constexpr unsigned kMaxMatrixDofs = 5000;

/// dof_count in [1, kMaxMatrixDofs]; one label per DOF with a station id >= 0
/// and a finite station; stiffness and mass dof_count^2 finite entries,
/// symmetric to 1e-8 of their largest entry; mass diagonal >= 0.
/// `where` prefixes the message, e.g. "LoadsRequest.aft_fuselage_override[0]".
void validate_structural_matrices(const flexmdo::StructuralMatrices& m, const std::string& where);

}  // namespace flexmdo::dds
