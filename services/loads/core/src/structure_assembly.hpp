#pragma once
// Internal to the loads core: the workspace of LinearModel's construction
// and the geometry helpers its stages share (structure.cpp: the case-file
// beams; stick_structure.cpp: a Nastran stick model's structure).
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/loads/structure.hpp"
#include "flexmdo/loads/vortex_lattice.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace flexmdo::loads {

namespace structure_detail {

using Eigen::MatrixXd;
using Eigen::Vector3d;

inline Eigen::Matrix3d skew(const Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

struct Frame {
  Vector3d d, e2, e3, t;
};

// A lifting surface's axes along a direction d of its reference axis: e2
// chordwise (body x made normal to d), e3 the normal (up; starboard for the
// fin), t the torsion axis (d, or -d to keep the axes right-handed).
inline Frame surface_frame(Vector3d d, BeamRole role) {
  Frame f;
  f.d = d.normalized();
  f.e2 = (Vector3d::UnitX() - Vector3d::UnitX().dot(f.d) * f.d).normalized();
  Vector3d n = f.e2.cross(f.d);
  double s = 1;
  const bool vertical = role == BeamRole::VerticalTail;
  if ((vertical && n.y() < 0) || (!vertical && n.z() < 0)) {
    n = -n;
    s = -1;
  }
  f.e3 = n;
  f.t = s * f.d;
  return f;
}

// The axes of a straight beam (fuselage along body x; a surface from its sweep and dihedral).
inline Frame beam_frame(const Beam& b) {
  Frame f;
  if (is_fuselage(b.role)) {
    f.d = Vector3d::UnitX() * (b.role == BeamRole::ForeFuselage ? -1.0 : 1.0);
    f.e2 = Vector3d::UnitY();
    f.e3 = Vector3d::UnitZ();
    f.t = f.d;
    return f;
  }
  const double sl = std::sin(b.sweep_rad), cl = std::cos(b.sweep_rad);
  const double sd = std::sin(b.dihedral_rad), cd = std::cos(b.dihedral_rad);
  if (b.role == BeamRole::VerticalTail) return surface_frame(Vector3d(sl, 0, cl), b.role);
  const double side = (b.role == BeamRole::LeftWing || b.role == BeamRole::LeftHorizontalTail) ? -1 : 1;
  return surface_frame(Vector3d(sl * cd, side * cl * cd, sd), b.role);
}

// Each element's axes: the beam's for a straight axis; along each element
// of a polyline (its nodes lie on the polyline, kinks at nodes).
inline std::vector<Frame> element_frames(const Beam& b) {
  const std::size_t elements = b.sections.size() - 1;
  if (b.reference_axis_m.empty()) return std::vector<Frame>(elements, beam_frame(b));
  const std::vector<double> at = polyline_stations_m(b.reference_axis_m);
  std::vector<Frame> out;
  for (std::size_t e = 0; e < elements; ++e) {
    const double mid = 0.5 * (b.sections[e].station_m + b.sections[e + 1].station_m);
    std::size_t k = 0;
    while (k + 2 < at.size() && at[k + 1] < mid) ++k;
    const Vector3d d = b.reference_axis_m[k + 1] - b.reference_axis_m[k];
    if (is_fuselage(b.role)) {  // a Nastran fuselage chain: along its GRIDs, loads in body axes
      Frame f = beam_frame(b);
      f.d = f.t = d.normalized();
      out.push_back(f);
      continue;
    }
    out.push_back(surface_frame(d, b.role));
  }
  return out;
}

// 6 x n kinematics of the rigid body at point r: translation and rotation.
inline MatrixXd rigid_kinematics(const Vector3d& r, int n) {
  MatrixXd j = MatrixXd::Zero(6, n);
  j.block<3, 1>(0, 0) = Vector3d::UnitY();
  j.block<3, 1>(0, 1) = Vector3d::UnitZ();
  const Vector3d axes[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  for (int k = 0; k < 3; ++k) {
    j.block<3, 1>(0, 2 + k) = axes[k].cross(r);
    j.block<3, 1>(3, 2 + k) = axes[k];
  }
  return j;
}

// Shifts 6 x n node kinematics to a point at offset o from the node.
inline MatrixXd shifted(const MatrixXd& j, const Vector3d& o) {
  MatrixXd s = j;
  s.topRows<3>() -= skew(o) * j.bottomRows<3>();
  return s;
}

inline Eigen::Matrix4d hermite(double ei, double l) {
  Eigen::Matrix4d k;
  k << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l, 6 * l,
      2 * l * l, -6 * l, 4 * l * l;
  return k * (ei / (l * l * l));
}

inline Vector3d label_axis(DofKind k) {
  switch (k) {
    case DofKind::TranslationX:
    case DofKind::RotationX: return Vector3d::UnitX();
    case DofKind::TranslationY:
    case DofKind::RotationY: return Vector3d::UnitY();
    default: return Vector3d::UnitZ();
  }
}
inline bool label_is_rotation(DofKind k) {
  return k == DofKind::RotationX || k == DofKind::RotationY || k == DofKind::RotationZ;
}

struct NodeRef {
  int beam = -1;
  int node = -1;
};

// Kinematics (6 x n) at span station s of beam b, rigid part included, and
// the element between which nodes k, k + 1 it lies, at what fraction xi.
struct SpanPoint {
  MatrixXd js;
  int k = 0;
  double xi = 0;
  Vector3d r = Vector3d::Zero();
};

// One element from its force point and the point where its angle of attack
// is taken (the strip's 3/4 chord, or the panel's control point).
struct ElementGeometry {
  MatrixXd js, jac;
  int k = 0;
  double xi = 0;
  double downwash_gradient = 0;
  Vector3d force_offset = Vector3d::Zero();  // force point from the axis point the kinematics ride on
};

// The aft fuselage's DOFs at each station, in the override layout.
inline constexpr DofKind kAftLayout[5] = {DofKind::TranslationY, DofKind::TranslationZ, DofKind::RotationX, DofKind::RotationY,
                               DofKind::RotationZ};


}  // namespace structure_detail

using namespace structure_detail;

// The workspace of LinearModel's construction: the full model (every DOF,
// before the massless slopes are condensed) as the stages build it.
struct LinearModel::Assembly {
  const std::vector<Beam>* beams = nullptr;
  double qdyn = 0;
  int nb = 0;
  std::vector<std::vector<Frame>> frames;  ///< per beam, per element
  std::vector<std::vector<double>> polyline_at;  ///< per beam: stations of its polyline's points (empty: straight)
  std::vector<DofInfo> full;
  std::vector<std::vector<int>> first_dof;
  int n = 0;
  std::vector<NodeRef> parent;
  std::vector<std::vector<MatrixXd>> jel;
  std::vector<std::vector<Vector3d>> pos;
  std::vector<std::vector<int>> node_id;
  int node_count = 0;
  int aft = -1;
  bool overridden = false;
  MatrixXd kfull;
  MatrixXd kaft;
  MatrixXd maft;
  MatrixXd kov_full;
  MatrixXd lrfull;
  MatrixXd mfull;
  Eigen::VectorXd q0full;
  MatrixXd kafull;
  MatrixXd cafull;
  MatrixXd bufull;
  bool lattice = false;
  std::vector<ElementGeometry> egeo;
  std::vector<LatticePanel> panels;  ///< vortex lattice only
  MatrixXd fq;
  MatrixXd bgfull;
  MatrixXd pdfull;
  // A Nastran structure (stick_structure.cpp).
  StickMatrices fe;
  std::vector<int> fe_column;         ///< per FE DOF: its column in the model (-1: the reference GRID's, held)
  std::vector<MatrixXd> fe_jel;       ///< per FE node: 6 x n elastic kinematics, basic (body) axes
  std::vector<Vector3d> fe_pos;       ///< per FE node: position
  std::vector<std::pair<int, int>> fe_chain;  ///< per FE node: (beam, index) of its chain (first), or (-1, -1)
  Eigen::SparseMatrix<double> fe_aft_springs;  ///< the aft chain's bending, shear and torsion (FE DOFs)

  /// The 5 rigid-body DOFs of the body frame, first in every model.
  void add_rigid_dofs() {
    const char* names[5] = {"rigid/lateral", "rigid/plunge", "rigid/roll", "rigid/pitch", "rigid/yaw"};
    const DofType types[5] = {DofType::RigidLateral, DofType::RigidPlunge, DofType::RigidRoll, DofType::RigidPitch,
                              DofType::RigidYaw};
    const Vector3d axes[5] = {Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY(),
                              Vector3d::UnitZ()};
    for (int k = 0; k < 5; ++k) full.push_back({types[k], -1, -1, axes[k], names[k]});
  }

  /// A node's axes: those of the element inboard of it (outboard at the root).
  const Frame& node_frame(int b, std::size_t i) const { return frames[b][i == 0 ? 0 : i - 1]; }

  /// The point of beam b's reference axis at a station [m] from its root.
  Vector3d axis_point(int b, double station) const {
    const auto& beam = (*beams)[b];
    if (beam.reference_axis_m.empty()) return beam.attach_m + station * frames[b][0].d;
    const auto& at = polyline_at[b];
    std::size_t k = 0;
    while (k + 2 < at.size() && at[k + 1] < station) ++k;
    const double xi = (station - at[k]) / (at[k + 1] - at[k]);
    return beam.reference_axis_m[k] + xi * (beam.reference_axis_m[k + 1] - beam.reference_axis_m[k]);
  }

  /// The station of the reference axis point nearest to a point.
  double station_of(int b, const Vector3d& point) const {
    const auto& beam = (*beams)[b];
    if (beam.reference_axis_m.empty()) return (point - beam.attach_m).dot(frames[b][0].d);
    const auto& p = beam.reference_axis_m;
    const auto& at = polyline_at[b];
    double best = std::numeric_limits<double>::infinity(), station = 0;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
      const Vector3d seg = p[k + 1] - p[k];
      const double len = at[k + 1] - at[k];
      double along = (point - p[k]).dot(seg) / len;
      // The first and last segments run on past the polyline's ends.
      if (k > 0) along = std::max(along, 0.0);
      if (k + 2 < p.size()) along = std::min(along, len);
      const double dist = (point - (p[k] + along / len * seg)).norm();
      if (dist < best) {
        best = dist;
        station = at[k] + along;
      }
    }
    return station;
  }

  SpanPoint span_point(int b, double station) const {
    const auto& beam = (*beams)[b];
    SpanPoint p;
    std::size_t k = 0;
    while (k + 2 < beam.sections.size() && beam.sections[k + 1].station_m < station) ++k;
    const double s0 = beam.sections[k].station_m, s1 = beam.sections[k + 1].station_m;
    p.xi = std::clamp((station - s0) / (s1 - s0), 0.0, 1.0);
    p.k = static_cast<int>(k);
    p.r = axis_point(b, station);
    p.js = (1 - p.xi) * jel[b][k] + p.xi * jel[b][k + 1] + rigid_kinematics(p.r, n);
    return p;
  }

  /// How a labelled DOF of the aft fuselage moves: its elastic motion, the
  /// same relative to the rigid motion of the beam's root node (what its
  /// springs strain; equal where the root is the frame), or all of it.
  enum class LabelMotion { Elastic, RelativeToRoot, Total };

  MatrixXd label_rows(const std::vector<DofLabel>& labels, LabelMotion motion) const {
    MatrixXd rows(labels.size(), n);
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const auto& l = labels[k];
      MatrixXd j = jel[aft][l.station_id];
      if (motion == LabelMotion::Total) j += rigid_kinematics(pos[aft][l.station_id], n);
      if (motion == LabelMotion::RelativeToRoot) j -= shifted(jel[aft][0], pos[aft][l.station_id] - pos[aft][0]);
      const Vector3d axis = label_axis(l.kind);
      rows.row(static_cast<int>(k)) = axis.transpose() * (label_is_rotation(l.kind) ? j.bottomRows<3>() : j.topRows<3>());
    }
    return rows;
  }
};

}  // namespace flexmdo::loads
