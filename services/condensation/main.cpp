// flexmdo-condensation / flexmdo-condensation-beam: new stiffness and mass
// matrices of the aft fuselage from its sized sections (docs/condensation.md).
// The same source builds both executables; FLEXMDO_CONDENSATION_BEAM picks
// the thin-walled beam implementation instead of the shell model.
//
//   flexmdo-condensation condense CASE.yaml --sections SECTIONS.json [--concept C] --out DIR
//   flexmdo-condensation serve          (flexmdo/condensation/request -> reply)
//   flexmdo-condensation request CASE.yaml --sections SECTIONS.json --out DIR   (a client of serve,
//       answered by whichever implementation serves)
#include "condensation_node.hpp"

#include "flexmdo/loads/case_file.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/service_main.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/util/errors.hpp"

#include <cstdio>
#include <iostream>

namespace flexmdo::condensation {

#ifdef FLEXMDO_CONDENSATION_BEAM
constexpr Implementation kImplementation = Implementation::Beam;
#else
constexpr Implementation kImplementation = Implementation::Shell;
#endif

/// The loads model's aft fuselage stations of a case (the master stations).
std::vector<double> aft_fuselage_stations_m(const std::string& case_path) {
  try {
    return loads::aft_fuselage_stations_m(loads::read_case_file(case_path));
  } catch (const InvalidInput& e) {
    throw InvalidInput(case_path + ": " + e.what());
  }
}

int run_condense(const std::string& case_path, const std::string& sections, const std::string& concept,
                 const std::string& out_dir) {
  const auto request = request_from_files(case_path, aft_fuselage_stations_m(case_path), sections, concept);
  flexmdo::CondensationReply reply;
  condense(request, kImplementation, reply);
  write_outputs(out_dir, request, reply, kImplementation);
  std::printf("%s condense %s (%s): %u DOFs of the aft fuselage, root held, from a %u-DOF model\n",
              implementation_name(kImplementation), case_path.c_str(), sections.c_str(), reply.matrices().dof_count(),
              reply.full_dofs());
  std::printf("  checks: %s\n  structural mass %.2f kg (%.2f kg of it on the held root ring, carried by the joint, "
              "not in the condensed M); first frequencies (root held):",
              reply.checks_report().c_str(), reply.structural_mass_kg(), reply.held_root_mass_kg());
  for (std::size_t i = 0; i < std::min<std::size_t>(4, reply.frequencies_hz().size()); ++i) {
    std::printf(" %.2f", reply.frequencies_hz()[i]);
  }
  std::printf(" Hz\n  wrote %s/stiffness.mtx, mass.mtx, dof_labels.csv, condensation.json%s\n", out_dir.c_str(),
              kImplementation == Implementation::Shell ? ", aft_fuselage.bdf" : "");
  return reply.checks_passed() ? 0 : 3;
}

int run_request(const dds::ParticipantOptions& popts, const std::string& case_path, const std::string& sections,
                const std::string& concept, const std::string& out_dir, double timeout_s) {
  const auto request = request_from_files(case_path, aft_fuselage_stations_m(case_path), sections, concept);
  dds::ServiceClient<CondensationRequestPubSubType, CondensationReplyPubSubType> client(
      popts, "condensation", "condensation-client", "flexmdo-condensation");
  const CondensationReply reply = client.call(request, timeout_s, std::min(20.0, timeout_s));
  if (reply.status().code() != REPLY_OK) {
    std::fprintf(stderr, "condensation request: the service answered: %s\n", reply.status().message().c_str());
    return 2;
  }
  const Implementation served = reply.matrices().implementation() == implementation_name(Implementation::Beam)
                                    ? Implementation::Beam
                                    : Implementation::Shell;
  write_outputs(out_dir, request, reply, served);
  std::printf("condensation request: %u DOFs condensed by %s (%s); first frequency %.2f Hz; wrote %s\n",
              reply.matrices().dof_count(), reply.matrices().implementation().c_str(),
              reply.header().sender_instance().c_str(), reply.frequencies_hz().empty() ? 0.0 : reply.frequencies_hz()[0],
              out_dir.c_str());
  return reply.checks_passed() ? 0 : 3;
}

int run_serve(const dds::ParticipantOptions& popts, const dds::ServerOptions& sopts) {
  return dds::run_service<CondensationRequestPubSubType, CondensationReplyPubSubType>(
      popts, "condensation", implementation_name(kImplementation), [](dds::Participant&, dds::StatusPublisher&) {
        return [](const CondensationRequest& req, CondensationReply& rep) { condense(req, kImplementation, rep); };
      },
      "", sopts);
}

}  // namespace flexmdo::condensation

int main(int argc, char** argv) {
  using flexmdo::condensation::kImplementation;
  const std::string name = flexmdo::condensation::implementation_name(kImplementation);
  CLI::App app{name + ": condensed stiffness and mass matrices of the aft fuselage" +
               (kImplementation == flexmdo::condensation::Implementation::Beam ? " (thin-walled beam theory)"
                                                                              : " (shell model)")};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  std::string case_path, sections, concept, out_dir = "condensation-out";
  auto* condense = app.add_subcommand("condense", "condense a case's sized sections without DDS");
  condense->add_option("case", case_path, "case file (YAML): outline, aircraft, optional condensation mesh")->required();
  condense->add_option("--sections", sections, "sections.json of flexmdo-section-sizer")->required();
  condense->add_option("--concept", concept, "which run of sections.json (default: the first)");
  condense->add_option("--out", out_dir, "output folder");
  auto* serve = app.add_subcommand("serve", "serve condensation requests over DDS until SIGINT/SIGTERM");
  flexmdo::dds::ServerOptions sopts;
  flexmdo::dds::add_server_options(*serve, sopts);
  double timeout_s = 300;
  auto* request = app.add_subcommand("request", "send a case's sections to a running condensation service");
  request->add_option("case", case_path, "case file (YAML)")->required();
  request->add_option("--sections", sections, "sections.json of flexmdo-section-sizer")->required();
  request->add_option("--concept", concept, "which run of sections.json (default: the first)");
  request->add_option("--out", out_dir, "output folder");
  request->add_option("--timeout-s", timeout_s, "how long to wait [s]")->check(CLI::Range(1.0, 86400.0));
  CLI11_PARSE(app, argc, argv);
  return flexmdo::dds::run_reporting_errors(name, [&] {
    if (*condense) return flexmdo::condensation::run_condense(case_path, sections, concept, out_dir);
    if (*serve) return flexmdo::condensation::run_serve(popts, sopts);
    if (*request) return flexmdo::condensation::run_request(popts, case_path, sections, concept, out_dir, timeout_s);
    return 0;
  });
}
