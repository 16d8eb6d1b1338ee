#include "echo_node.hpp"

#include "flexmdo/dds/validate.hpp"
#include "flexmdo/util/checksum.hpp"
#include "flexmdo/util/errors.hpp"

#include <chrono>
#include <cmath>
#include <thread>

namespace flexmdo::echo {

std::uint64_t matrices_checksum(const flexmdo::StructuralMatrices& m) {
  return fnv1a(m.mass_si(), fnv1a(m.stiffness_si()));
}

void handle(const flexmdo::EchoRequest& request, flexmdo::EchoReply& reply) {
  const std::string where = "EchoRequest";
  for (std::size_t i = 0; i < request.payload().size(); ++i) {
    require_finite(where, "payload[" + std::to_string(i) + "]", request.payload()[i]);
  }
  if (request.repeat_count() < 0 || request.repeat_count() > 1000) {
    throw InvalidInput(where + ": repeat_count = " + std::to_string(request.repeat_count()) +
                       " is outside the allowed range [0, 1000]");
  }
  require_in_range(where, "work_time_s", request.work_time_s(), 0.0, 600.0);
  const auto& m = request.matrices();
  if (m.dof_count() != 0 || !m.dof_labels().empty() || !m.stiffness_si().empty() ||
      !m.mass_si().empty()) {
    dds::validate_structural_matrices(m, where + ".matrices");
  }
  if (request.work_time_s() > 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(request.work_time_s()));
  }
  auto& out = reply.payload();
  out.clear();
  out.reserve(request.payload().size() * (1 + static_cast<std::size_t>(request.repeat_count())));
  for (int r = 0; r <= request.repeat_count(); ++r) {
    out.insert(out.end(), request.payload().begin(), request.payload().end());
  }
  reply.checksum(fnv1a(request.payload(), matrices_checksum(m)));
}

flexmdo::StructuralMatrices make_test_matrices(unsigned n) {
  flexmdo::StructuralMatrices m;
  m.component_name("test_matrices");
  m.dof_count(n);
  m.implementation("flexmdo-echo");
  m.dof_labels().resize(n);
  for (unsigned i = 0; i < n; ++i) {
    m.dof_labels()[i].station_id(static_cast<int>(i / 3));
    m.dof_labels()[i].station_m(0.5 * (i / 3));
    m.dof_labels()[i].kind(static_cast<flexmdo::DofKind>(i % 3 + 1));
  }
  m.stiffness_si().resize(static_cast<std::size_t>(n) * n);
  m.mass_si().resize(static_cast<std::size_t>(n) * n);
  for (unsigned j = 0; j < n; ++j) {
    for (unsigned i = 0; i < n; ++i) {
      const double s = std::sin(0.37 * (i + j) + 0.11 * i * j);  // symmetric in (i, j)
      const std::size_t k = i + static_cast<std::size_t>(j) * n;
      m.stiffness_si()[k] = (i == j ? 1e7 : 0.0) + 1e5 * s;
      m.mass_si()[k] = (i == j ? 10.0 : 0.0) + 0.01 * s * s;
    }
  }
  return m;
}

}  // namespace flexmdo::echo
