#pragma once
// Shell model of a polygonal aft fuselage from equivalent panel properties,
// and its static (Guyan) condensation to the beam DOFs of the loads model
// (docs/condensation.md). No DDS here.
#include "flexmdo/condensation/shell.hpp"
#include "flexmdo/domain/outline.hpp"
#include "flexmdo/domain/structural.hpp"

#include <array>
#include <string>
#include <vector>

namespace flexmdo::condensation {

// DOF labels, matrices and the outline are the shared domain's.
using domain::DofKind;
using domain::DofLabel;
using domain::FuselageOutline;
using domain::to_string;

/// Properties of the 12 (panel_count) panels over one section [start, end).
struct SectionProperties {
  double start_m = 0, end_m = 0;
  std::vector<ShellSection> panels;  ///< panel 1 on the crown, then towards +y
  double frame_mass_kg = 0;          ///< one frame at start_m, lumped on its ring
};

struct ShellModelSpec {
  FuselageOutline outline;                 ///< the section sizer's; sections cover [0, outline.length_m]
  std::vector<SectionProperties> sections;
  std::vector<double> master_station_m;  ///< the loads model's aft fuselage stations: 0 (held), ..., length_m
  std::vector<DofKind> retained = {DofKind::TranslationY, DofKind::TranslationZ, DofKind::RotationX,
                                   DofKind::RotationY, DofKind::RotationZ};
  /// Master stations whose DOFs are retained (indices 1 .. n-1); empty: all.
  /// The others keep their rigid ring but are condensed (a coarser Guyan
  /// basis of the same model).
  std::vector<int> retained_stations;
  int elements_per_panel = 2;            ///< across each panel's width, [1, 50]
  double max_element_length_m = 0.1;     ///< along the fuselage, > 0
  ElementOptions element;
};

void validate(const ShellModelSpec& spec);

/// The shell mesh (for the Nastran bulk data and for checks).
struct ShellMesh {
  struct Quad {
    std::array<int, 4> nodes;  ///< counter-clockwise in (axial, circumferential)
    int section = 0, panel = 0;
  };
  std::vector<double> ring_station_m;
  int nodes_per_ring = 0;
  std::vector<Eigen::Vector3d> nodes;
  std::vector<Quad> quads;
  std::vector<int> master_ring;  ///< ring index of each master station
};

ShellMesh build_mesh(const ShellModelSpec& spec);

/// The model's stations (rings of the shell, nodes of the beam): the
/// masters, the section boundaries and every max_element_length_m between.
std::vector<double> model_stations(const ShellModelSpec& spec);
/// Index of the station nearest x.
int nearest_station(const std::vector<double>& stations, double x);

struct ModelSize {
  int nodes = 0, elements = 0, full_dofs = 0, condensed_dofs = 0, retained_dofs = 0;
  long stiffness_nonzeros = 0;
};

struct CondensationChecks {
  double symmetry_error = 0;        ///< max |K - K^T| / max |K| before symmetrising
  double min_stiffness_eigenvalue = 0, max_stiffness_eigenvalue = 0;
  bool positive_definite = false;   ///< root held
  std::vector<double> frequencies_hz;  ///< of the condensed model, lowest first
  bool frequencies_real = false;    ///< every eig(K - lambda M) real and >= 0
  double structural_mass_kg = 0;    ///< of the shell model (panels and frames)
  /// Of structural_mass_kg, what sits on the held root ring (half the first
  /// bay's panels, a frame at station 0): carried by the joint, not in the condensed M.
  double held_root_mass_kg = 0;
};

/// The matrices (labels, stiffness, mass: SI, one row per label) with the
/// model's size, checks and timings.
struct CondensedMatrices : domain::StructuralMatrices {
  ModelSize size;
  CondensationChecks checks;
  double assembly_s = 0, factorisation_s = 0, condensation_s = 0;
};

/// Builds the shell model (rings of nodes at every master station, section
/// boundary and subdivision; rectangular elements of each ring bay and
/// panel strip), ties each master station's ring to a master node on the
/// axis by an RBE2 (rigid ring), holds the root master, and condenses to
/// the retained master DOFs. Throws InvalidInput for bad input (naming the
/// section, panel or station) and std::runtime_error when a check fails
/// (a mechanism: the message names the DOF).
CondensedMatrices condense_shell(const ShellModelSpec& spec);

/// Frequencies of the uncondensed shell model with the same constraints
/// (the massless rotations condensed exactly, the rest dense): an oracle for
/// small models only (at most 4000 translational DOFs).
std::vector<double> full_model_frequencies_hz(const ShellModelSpec& spec, int count);

/// Eigen-frequencies [Hz] of K x = w^2 M x, lowest first; throws when M is
/// not positive definite.
std::vector<double> frequencies_hz(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass);

}  // namespace flexmdo::condensation
