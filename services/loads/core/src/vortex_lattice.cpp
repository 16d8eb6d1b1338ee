#include "flexmdo/loads/vortex_lattice.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>
#include <string>

namespace flexmdo::loads {

namespace {

using Eigen::Vector3d;

constexpr double kCore = 1e-10;  // relative distance below which a point is on a filament

// Biot-Savart for a straight filament from a to b of unit circulation.
Vector3d segment_velocity(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d r1 = p - a, r2 = p - b, r0 = b - a;
  const Vector3d cross = r1.cross(r2);
  const double c2 = cross.squaredNorm();
  const double n1 = r1.norm(), n2 = r2.norm();
  if (c2 <= kCore * kCore * r0.squaredNorm() * r0.squaredNorm() || n1 == 0 || n2 == 0) return Vector3d::Zero();
  return cross / (4 * M_PI * c2) * r0.dot(r1 / n1 - r2 / n2);
}

// A filament from a to infinity along the unit vector u, unit circulation.
Vector3d semi_infinite_velocity(const Vector3d& p, const Vector3d& a, const Vector3d& u) {
  const Vector3d r = p - a;
  const Vector3d cross = u.cross(r);
  const double c2 = cross.squaredNorm();
  const double n = r.norm();
  if (n == 0 || c2 <= kCore * kCore * n * n) return Vector3d::Zero();
  return cross / (4 * M_PI * c2) * (1 + u.dot(r) / n);
}

}  // namespace

Vector3d horseshoe_velocity(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d x = Vector3d::UnitX();
  return segment_velocity(p, a, b) + semi_infinite_velocity(p, b, x) - semi_infinite_velocity(p, a, x);
}

std::vector<LatticePanel> surface_panels(const std::vector<Vector3d>& le, const std::vector<double>& chord,
                                         int chordwise) {
  if (chordwise < 1 || chordwise > 100) {
    throw InvalidInput("vortex lattice: chordwise panels = " + std::to_string(chordwise) + " must be in [1, 100]");
  }
  return surface_panels(le, chord, equal_fractions(chordwise));
}

std::vector<double> equal_fractions(int n) {
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(static_cast<double>(i) / n);
  return out;
}

std::vector<LatticePanel> surface_panels(const std::vector<Vector3d>& le, const std::vector<double>& chord,
                                         const std::vector<double>& fractions) {
  const std::size_t chordwise = fractions.size() < 2 ? 0 : fractions.size() - 1;
  if (chordwise < 1 || chordwise > 100 || fractions.front() != 0 || fractions.back() != 1) {
    throw InvalidInput("vortex lattice: the chordwise divisions must run from 0 to 1 with 1 to 100 panels (has " +
                       std::to_string(fractions.size()) + " fractions)");
  }
  for (std::size_t i = 0; i < chordwise; ++i) {
    if (!(fractions[i + 1] > fractions[i])) {
      throw InvalidInput("vortex lattice: chordwise fraction " + std::to_string(i + 1) + " = " +
                         format_value(fractions[i + 1]) + " does not rise above the one before, " + format_value(fractions[i]));
    }
  }
  if (le.size() < 2 || le.size() != chord.size()) {
    throw InvalidInput("vortex lattice: a surface needs at least 2 sections with one chord each (has " +
                       std::to_string(le.size()) + " leading-edge points and " + std::to_string(chord.size()) +
                       " chords)");
  }
  for (std::size_t k = 0; k < chord.size(); ++k) {
    if (!(chord[k] >= 0) || !std::isfinite(chord[k])) {
      throw InvalidInput("vortex lattice: chord of section " + std::to_string(k) + " = " + format_value(chord[k]) +
                         " must be >= 0");
    }
  }
  const Vector3d x = Vector3d::UnitX();
  std::vector<LatticePanel> out;
  for (std::size_t k = 0; k + 1 < le.size(); ++k) {
    const Vector3d span = le[k + 1] - le[k];
    const Vector3d across = span - span.dot(x) * x;  // span projected normal to the stream
    if (across.norm() == 0) {
      throw InvalidInput("vortex lattice: sections " + std::to_string(k) + " and " + std::to_string(k + 1) +
                         " lie on one stream line");
    }
    const Vector3d normal = x.cross(across).normalized();
    const double mean_chord = 0.5 * (chord[k] + chord[k + 1]);
    if (!(mean_chord > 0)) {
      throw InvalidInput("vortex lattice: the panel between sections " + std::to_string(k) + " and " +
                         std::to_string(k + 1) + " has no chord");
    }
    for (std::size_t i = 0; i < chordwise; ++i) {
      const double f0 = fractions[i], df = fractions[i + 1] - fractions[i];
      auto at = [&](std::size_t s, double f) -> Vector3d { return le[s] + f * chord[s] * x; };
      LatticePanel p;
      p.bound_a_m = at(k, f0 + 0.25 * df);
      p.bound_b_m = at(k + 1, f0 + 0.25 * df);
      p.control_m = 0.5 * (at(k, f0 + 0.75 * df) + at(k + 1, f0 + 0.75 * df));
      p.normal = normal;
      p.area_m2 = df * mean_chord * across.norm();
      out.push_back(p);
    }
  }
  return out;
}

VortexLattice::VortexLattice(std::vector<LatticePanel> panels) : panels_(std::move(panels)) {
  const int n = size();
  if (n == 0) throw InvalidInput("vortex lattice: no panels");
  Eigen::MatrixXd aic(n, n);  // normalwash at control point i per unit circulation of panel j
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      aic(i, j) = horseshoe_velocity(panels_[i].control_m, panels_[j].bound_a_m, panels_[j].bound_b_m)
                      .dot(panels_[i].normal);
    }
  }
  lu_.compute(aic);
  const double det_scale = aic.cwiseAbs().maxCoeff();
  const double pivot = lu_.matrixLU().diagonal().cwiseAbs().minCoeff();
  if (!(pivot > 1e-12 * det_scale)) {
    throw InvalidInput("vortex lattice: the influence matrix is singular (smallest pivot " + format_value(pivot) +
                       " of " + format_value(det_scale) + "): two panels coincide?");
  }
  // Flow tangency: aic Gamma = -V alpha (the free stream crosses a panel at
  // angle alpha with normal velocity V alpha). Kutta-Joukowski on the bound
  // segment: N_j = rho V (x cross l_j) . n_j Gamma_j = q * 2 s_j Gamma_j / V.
  Eigen::VectorXd s(n);
  for (int j = 0; j < n; ++j) {
    s(j) = Vector3d::UnitX().cross(panels_[j].bound_b_m - panels_[j].bound_a_m).dot(panels_[j].normal);
  }
  force_ = -2.0 * s.asDiagonal() * lu_.solve(Eigen::MatrixXd::Identity(n, n));
}

Eigen::VectorXd VortexLattice::circulation(const Eigen::VectorXd& alpha, double v) const {
  return lu_.solve(-v * alpha);
}

Vector3d VortexLattice::induced_velocity(const Vector3d& p, const Eigen::VectorXd& gamma) const {
  Vector3d out = Vector3d::Zero();
  for (int j = 0; j < size(); ++j) out += gamma(j) * horseshoe_velocity(p, panels_[j].bound_a_m, panels_[j].bound_b_m);
  return out;
}

}  // namespace flexmdo::loads
