#pragma once
// Finite elements of a 3-D beam-stick model (stick_model.hpp): 12-DOF beam
// elements (Euler-Bernoulli, or Timoshenko where the property has shear
// factors), lumped masses (half of each element's mass at each node, no
// rotary inertia: Nastran's default lumped mass), rigid masses with
// offsets, rigid links eliminated exactly, constraints removed. Sparse
// assembly; the lowest modes by a sparse shift-invert Lanczos (Spectra).
#include "flexmdo/loads/stick_model.hpp"

#include <Eigen/SparseCore>

#include <set>
#include <utility>
#include <vector>

namespace flexmdo::loads {

/// One DOF of the assembled model: node id and component 1-6 (T1 T2 T3 R1
/// R2 R3 of the node's displacement axes).
struct StickDof {
  int node = 0;
  int component = 0;
};

struct StickMatrices {
  std::vector<StickDof> dofs;               ///< the independent, unconstrained DOFs
  Eigen::SparseMatrix<double> stiffness;    ///< SI per DOF pair
  Eigen::SparseMatrix<double> mass;
  /// Full (6 per node, node order) DOFs from the independent ones: u = T q.
  Eigen::SparseMatrix<double> expansion;
  std::vector<int> node_ids;                ///< node order of the full DOFs
  /// Before constraints and rigid links: 6 per node (node order, each
  /// node's DOFs in its displacement axes); the mass is block diagonal
  /// (lumped, and each node's rigid masses about it).
  Eigen::SparseMatrix<double> full_stiffness, full_mass;
  double total_mass_kg = 0;                 ///< beams (structural and non-structural) and point masses
  /// GRIDs no element, mass or rigid link uses (aerodynamic grids, spline
  /// or orientation points of a loads deck): their DOFs are left out.
  std::vector<int> unused_nodes;
};

struct StickAssemblyOptions {
  /// Elements (CBAR/CBEAM ids) that keep only their axial stiffness E A / L
  /// (torsion, bending and shear left out), their masses as they are: the
  /// aft fuselage chain whose bending and torsion an override replaces.
  std::set<int> axial_only_elements;
};

/// Assembles the model. InvalidInput naming the card (file:line: CARD id),
/// the field and its value for: an element whose node or property is
/// missing, a zero-length element, an orientation along the element, a
/// property without positive A, I1, I2, J, E, G, a rigid link whose
/// dependent node is also dependent in another link's same component.
StickMatrices assemble_stick(const StickModel& model, const StickAssemblyOptions& options = {});

/// Static response K q = f for a load on the full DOFs (6 per node, node
/// order); the full displacements. InvalidInput when K is singular (a
/// free model, or a mechanism).
Eigen::VectorXd stick_static_response(const StickMatrices& matrices, const Eigen::VectorXd& full_load);

struct StickModes {
  std::vector<double> frequencies_hz;  ///< lowest first
  Eigen::MatrixXd shapes;              ///< full DOFs (6 per node), one column per mode, mass-normalised
};

/// The `count` lowest modes (rigid-body modes included, at ~0 Hz, for a
/// free model) by Lanczos on M x = nu (K - sigma M) x, sigma a small
/// negative shift. InvalidInput naming the GRID and component of a DOF
/// with neither stiffness nor mass (a mechanism), which has no mode.
StickModes stick_modes(const StickMatrices& matrices, int count);

/// The 6 x 6 rigid-body mass of a node's point masses about the node
/// (translation, rotation): m I, -m [r]x; m [r]x, J_cg + m ([r]x)^T [r]x.
Eigen::Matrix<double, 6, 6> rigid_mass_about_node(const PointMass& mass);

}  // namespace flexmdo::loads
