#pragma once
// The echo service's request handling, apart from its main so that tests and
// benchmarks use the same code.
//   reads:  flexmdo/echo/request (EchoRequest)
//   writes: flexmdo/echo/reply (EchoReply), flexmdo/status (ServiceStatus)
#include "echoPubSubTypes.h"

#include <cstdint>
#include <string>

namespace flexmdo::echo {

/// Checks a request (throws flexmdo::InvalidInput naming the member) and
/// fills the reply payload: the payload repeated 1 + repeat_count times and
/// the checksum of what arrived. Sleeps work_time_s to simulate work.
void handle(const flexmdo::EchoRequest& request, flexmdo::EchoReply& reply);

/// FNV-1a of the stiffness then the mass entries.
std::uint64_t matrices_checksum(const flexmdo::StructuralMatrices& m);

/// A symmetric, deterministic dof_count x dof_count test matrix pair with labels.
flexmdo::StructuralMatrices make_test_matrices(unsigned dof_count);

}  // namespace flexmdo::echo
