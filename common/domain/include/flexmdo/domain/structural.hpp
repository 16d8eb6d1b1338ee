#pragma once
// Beam degrees of freedom and the stiffness and mass matrices over them:
// what the condensation produces and the loads model takes in place of the
// aft fuselage's own beam (the IDL StructuralMatrices).
#include <Eigen/Core>

#include <string>
#include <vector>

namespace flexmdo::domain {

/// Kind of a beam DOF at a station, body axes (x aft, y starboard, z up).
enum class DofKind { TranslationX, TranslationY, TranslationZ, RotationX, RotationY, RotationZ };
/// "TX", "TY", "TZ", "RX", "RY", "RZ".
const char* to_string(DofKind kind);

struct DofLabel {
  int station_id = 0;   ///< index of the beam station, 1 .. n-1 (station 0, the root, is held)
  double station_m = 0; ///< along the beam's reference axis from its root
  DofKind kind = DofKind::TranslationY;
};

/// Stiffness and mass of one component over labelled DOFs, root held.
/// Entries in SI of their DOF pair: N/m, N/rad, N m/rad; kg, kg m, kg m^2.
struct StructuralMatrices {
  std::string component = "aft_fuselage";
  std::vector<DofLabel> labels;  ///< one per row and column
  Eigen::MatrixXd stiffness;
  Eigen::MatrixXd mass;
  std::string source;            ///< who made it, e.g. flexmdo-condensation
};

}  // namespace flexmdo::domain
