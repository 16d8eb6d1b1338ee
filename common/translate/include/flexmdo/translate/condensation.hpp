#pragma once
// condensation.idl: the condensation's request as the shell model it
// describes (the reply's matrices are StructuralMatrices, idl.hpp).
#include "flexmdo/condensation/condense.hpp"
#include "flexmdo/translate/idl.hpp"

#include "condensationPubSubTypes.h"

namespace flexmdo::translate {

/// The shell model of a request: the outline, the master stations, the mesh
/// options and per section its panels' shell sections (A and D of the
/// equivalent sandwich, its transverse shear G_c d^2 / t_c). Throws
/// InvalidInput prefixed "CondensationRequest: " naming the section, panel
/// and member.
condensation::ShellModelSpec from_idl(const flexmdo::CondensationRequest& request);

}  // namespace flexmdo::translate
