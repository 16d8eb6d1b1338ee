#pragma once
// A 3-D beam-stick model as loads departments keep it (Nastran bulk data):
// nodes at arbitrary positions, 12-DOF beam elements with their own
// orientation, lumped masses with offsets and inertia tensors, rigid links
// (RBE2) and single-point constraints. Plain data, SI units, basic
// coordinates unless a field says otherwise; read from bulk data by
// flexmdo::loads_case (read_bulk_data, docs/loads.md#nastran-stick-models),
// assembled by assemble_stick (stick_fe.hpp).
#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace flexmdo::loads {

/// Where a card came from, for messages: "deck.bdf:12: CBAR 101".
struct CardSource {
  std::string file;
  int line = 0;
  std::string card;  ///< e.g. "CBAR 101"
  std::string where() const { return file + ":" + std::to_string(line) + ": " + card; }
};

struct StickNode {
  int id = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< basic
  /// Columns: the node's displacement axes (GRID CD) in basic; identity for CD = 0.
  Eigen::Matrix3d displacement_axes = Eigen::Matrix3d::Identity();
  CardSource source;
};

/// A beam cross-section with its material: PBAR, PBARL or PBEAM (end A) with MAT1.
struct BeamProperty {
  int id = 0;
  double area_m2 = 0;
  double i1_m4 = 0;   ///< plane 1 (element x-y): bending that deflects along y, about z
  double i2_m4 = 0;   ///< plane 2 (element x-z): bending that deflects along z, about y
  double i12_m4 = 0;
  double j_m4 = 0;    ///< torsion constant
  double nonstructural_mass_kg_per_m = 0;
  /// Shear area factors (k A is the shear area) in planes 1 and 2; 0: rigid
  /// in shear (Euler-Bernoulli), what a blank PBAR K1/K2 means.
  double k1 = 0, k2 = 0;
  double e_Pa = 0, g_Pa = 0, density_kg_per_m3 = 0;
  CardSource source;
};

/// CBAR / CBEAM between two nodes; the orientation vector v (from GA, in
/// basic) fixes plane 1 as the x-v plane.
struct BeamElement {
  int id = 0;
  int property = 0;
  int node_a = 0, node_b = 0;
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();
  /// Rigid offsets of the element's ends from GA and GB (WA, WB), basic:
  /// the element runs between GA + offset_a and GB + offset_b.
  Eigen::Vector3d offset_a_m = Eigen::Vector3d::Zero(), offset_b_m = Eigen::Vector3d::Zero();
  /// Pin flags (PA, PB): digits 1-6 of the element's own DOFs at that end
  /// that carry no force (released), e.g. "456" for a hinge.
  std::string pins_a, pins_b;
  CardSource source;
};

/// CONM2: a rigid mass at an offset from its node, inertia about its centre
/// of gravity.
struct PointMass {
  int id = 0;
  int node = 0;
  double mass_kg = 0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();         ///< centre of gravity from the node, basic
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();    ///< about the centre of gravity, basic
  CardSource source;
};

/// CONM1: a general 6 x 6 mass matrix at a node (translation, rotation),
/// about the node, basic.
struct NodeMassMatrix {
  int id = 0;
  int node = 0;
  Eigen::Matrix<double, 6, 6> mass = Eigen::Matrix<double, 6, 6>::Zero();
  CardSource source;
};

/// RBE2: the dependent nodes' `components` (digits 1-6 of their
/// displacement axes) follow the independent node as a rigid body.
struct RigidLink {
  int id = 0;
  int independent = 0;
  std::string components;
  std::vector<int> dependent;
  CardSource source;
};

/// SPC1: `components` of `nodes` held at zero.
struct Constraint {
  std::string components;
  std::vector<int> nodes;
  CardSource source;
};

/// CAERO1: a flat trapezoid of lattice boxes; leading-edge points 1 (root)
/// and 4 (tip) in basic, chords along basic x; the spanwise and chordwise
/// divisions as fractions from 0 to 1 (equal from NSPAN, NCHORD, or from
/// the AEFACTs that LSPAN and LCHORD name).
struct AeroPanels {
  int id = 0;
  Eigen::Vector3d root_leading_edge_m = Eigen::Vector3d::Zero(), tip_leading_edge_m = Eigen::Vector3d::Zero();
  double root_chord_m = 0, tip_chord_m = 0;
  std::vector<double> span_fractions;
  std::vector<double> chord_fractions = {0.0, 1.0};
  CardSource source;
};

struct StickModel {
  std::string source;                       ///< the main file
  std::vector<StickNode> nodes;             ///< in file order
  std::vector<BeamProperty> properties;
  std::vector<BeamElement> beams;
  std::vector<PointMass> masses;
  std::vector<NodeMassMatrix> mass_matrices;  ///< CONM1
  std::vector<RigidLink> rigid_links;
  std::vector<Constraint> constraints;
  std::vector<AeroPanels> aero_panels;        ///< CAERO1: the vortex lattice's boxes
  /// Cards the model does not use, with their count (listed once, not errors).
  std::map<std::string, int> ignored_cards;
};

}  // namespace flexmdo::loads
