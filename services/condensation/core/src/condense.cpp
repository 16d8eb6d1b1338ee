#include "flexmdo/condensation/condense.hpp"

#include "outline.hpp"

#include "flexmdo/util/errors.hpp"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace flexmdo::condensation {

namespace {
using Eigen::Vector3d;
using Sparse = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Matrix3d skew(const Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}

/// The assembled model before condensation.
struct Model {
  std::vector<double> rings;             ///< ring stations
  int per_ring = 0;                      ///< nodes per ring
  std::vector<Vector3d> position;        ///< nodes
  Sparse k, m;                           ///< 6 DOFs per node, global
  std::vector<int> master_ring;          ///< ring index of each master station
  double mass_kg = 0;
  int elements = 0;
};

}  // namespace

std::vector<double> model_stations(const ShellModelSpec& s) {
  std::vector<double> fixed = s.master_station_m;
  for (const auto& sec : s.sections) {
    fixed.push_back(sec.start_m);
    fixed.push_back(sec.end_m);
  }
  std::sort(fixed.begin(), fixed.end());
  std::vector<double> unique;
  for (double x : fixed) {
    if (unique.empty() || x - unique.back() > 1e-9) unique.push_back(x);
  }
  std::vector<double> stations;
  for (std::size_t i = 0; i + 1 < unique.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((unique[i + 1] - unique[i]) / s.max_element_length_m - 1e-9)));
    for (int k = 0; k < n; ++k) stations.push_back(unique[i] + (unique[i + 1] - unique[i]) * k / n);
  }
  stations.push_back(unique.back());
  return stations;
}

int nearest_station(const std::vector<double>& stations, double x) {
  const auto it = std::min_element(stations.begin(), stations.end(),
                                   [x](double a, double b) { return std::abs(a - x) < std::abs(b - x); });
  return static_cast<int>(it - stations.begin());
}

namespace {

/// The mesh of a spec already validated.
ShellMesh mesh_of(const ShellModelSpec& s) {
  ShellMesh mesh;
  mesh.ring_station_m = model_stations(s);
  const auto& rings = mesh.ring_station_m;
  for (double x : s.master_station_m) mesh.master_ring.push_back(nearest_station(rings, x));
  // Nodes: the polygon's vertices (the section sizer's outline: panel 1
  // centred on the crown, then towards +y) and points along each panel.
  const int np = s.outline.panel_count, ne = s.elements_per_panel;
  mesh.nodes_per_ring = np * ne;
  const domain::FuselageOutline outline = s.outline;
  for (double x : rings) {
    const auto [a, b] = domain::half_axes_at(outline, x);
    for (const auto& panel : domain::elliptic_polygon(np, a, b, 1.0)) {
      const Vector3d v0(x, panel.start_m.x(), panel.start_m.y()), v1(x, panel.end_m.x(), panel.end_m.y());
      for (int e = 0; e < ne; ++e) mesh.nodes.push_back(v0 + (v1 - v0) * (static_cast<double>(e) / ne));
    }
  }
  const int per = mesh.nodes_per_ring;
  auto node = [&](int ring, int c) { return ring * per + (c % per); };
  for (std::size_t j = 0; j + 1 < rings.size(); ++j) {
    const double mid = 0.5 * (rings[j] + rings[j + 1]);
    int section = 0;
    for (std::size_t q = 0; q < s.sections.size(); ++q) {
      if (mid >= s.sections[q].start_m && mid <= s.sections[q].end_m) section = static_cast<int>(q);
    }
    const int r = static_cast<int>(j);
    for (int c = 0; c < per; ++c) {
      mesh.quads.push_back({{node(r, c), node(r + 1, c), node(r + 1, c + 1), node(r, c + 1)}, section, c / ne});
    }
  }
  return mesh;
}

Model assemble(const ShellModelSpec& s) {
  Model model;
  const ShellMesh mesh = mesh_of(s);
  model.rings = mesh.ring_station_m;
  model.master_ring = mesh.master_ring;
  model.per_ring = mesh.nodes_per_ring;
  model.position = mesh.nodes;
  const int nodes = static_cast<int>(model.position.size());
  Triplets kt, mt;
  auto node = [&](int ring, int c) { return ring * model.per_ring + (c % model.per_ring); };
  for (const auto& quad : mesh.quads) {
    const int* ids = quad.nodes.data();
      const Vector3d& p1 = model.position[ids[0]];
      const Vector3d& p2 = model.position[ids[1]];
      const Vector3d& p3 = model.position[ids[2]];
      const Vector3d& p4 = model.position[ids[3]];
      const double a = 0.5 * ((p2 - p1).norm() + (p3 - p4).norm());
      const double b = 0.5 * ((p4 - p1).norm() + (p3 - p2).norm());
      const Vector3d e1 = ((p2 - p1) + (p3 - p4)).normalized();
      const Vector3d e3 = e1.cross((p4 - p1) + (p3 - p2)).normalized();
      const Vector3d e2 = e3.cross(e1);
      Eigen::Matrix3d r;
      r.row(0) = e1;
      r.row(1) = e2;
      r.row(2) = e3;
      const ShellSection& section = s.sections[quad.section].panels[quad.panel];
      const Eigen::Matrix<double, 24, 24> kl = rectangle_stiffness(a, b, section, s.element);
      Eigen::Matrix<double, 24, 24> t = Eigen::Matrix<double, 24, 24>::Zero();
      for (int blk = 0; blk < 8; ++blk) t.block<3, 3>(3 * blk, 3 * blk) = r;
      const Eigen::Matrix<double, 24, 24> kg = t.transpose() * kl * t;
      for (int i = 0; i < 4; ++i) {
        for (int k = 0; k < 4; ++k) {
          for (int p = 0; p < 6; ++p) {
            for (int q = 0; q < 6; ++q) {
              const double v = kg(6 * i + p, 6 * k + q);
              if (v != 0) kt.emplace_back(6 * ids[i] + p, 6 * ids[k] + q, v);
            }
          }
        }
      }
      const double mass = section.mass_per_area_kg_per_m2 * a * b;
      model.mass_kg += mass;
      for (int i = 0; i < 4; ++i) {
        for (int p = 0; p < 3; ++p) mt.emplace_back(6 * ids[i] + p, 6 * ids[i] + p, mass / 4);
      }
      model.elements++;
  }
  // Frames: lumped on the ring nearest their station.
  for (const auto& q : s.sections) {
    if (q.frame_mass_kg <= 0) continue;
    const int ring = nearest_station(model.rings, q.start_m);
    for (int c = 0; c < model.per_ring; ++c) {
      for (int p = 0; p < 3; ++p) mt.emplace_back(6 * node(ring, c) + p, 6 * node(ring, c) + p, q.frame_mass_kg / model.per_ring);
    }
    model.mass_kg += q.frame_mass_kg;
  }
  model.k.resize(6 * nodes, 6 * nodes);
  model.k.setFromTriplets(kt.begin(), kt.end());
  model.m.resize(6 * nodes, 6 * nodes);
  model.m.setFromTriplets(mt.begin(), mt.end());
  return model;
}

/// q_full = T q_reduced: masters (6 each) first, then the nodes not on a
/// master ring (6 each); ring nodes follow their master rigidly (RBE2).
Sparse rbe2_map(const Model& model, const ShellModelSpec& s) {
  const int nodes = static_cast<int>(model.position.size()), masters = static_cast<int>(s.master_station_m.size());
  std::vector<int> master_of(nodes, -1);
  for (int m = 0; m < masters; ++m) {
    for (int c = 0; c < model.per_ring; ++c) master_of[model.master_ring[m] * model.per_ring + c] = m;
  }
  Triplets t;
  int next = 6 * masters;
  for (int n = 0; n < nodes; ++n) {
    if (master_of[n] < 0) {
      for (int p = 0; p < 6; ++p) t.emplace_back(6 * n + p, next + p, 1.0);
      next += 6;
      continue;
    }
    const int m = master_of[n];
    const Vector3d r = model.position[n] - Vector3d(s.master_station_m[m], 0, 0);
    // u_n = u_m + theta_m x r = u_m - skew(r) theta_m; theta_n = theta_m.
    const Eigen::Matrix3d sr = -skew(r);
    for (int p = 0; p < 3; ++p) {
      t.emplace_back(6 * n + p, 6 * m + p, 1.0);
      t.emplace_back(6 * n + 3 + p, 6 * m + 3 + p, 1.0);
      for (int q = 0; q < 3; ++q) {
        if (sr(p, q) != 0) t.emplace_back(6 * n + p, 6 * m + 3 + q, sr(p, q));
      }
    }
  }
  Sparse map(6 * nodes, next);
  map.setFromTriplets(t.begin(), t.end());
  return map;
}

Sparse select(const Sparse& a, const std::vector<int>& rows, const std::vector<int>& cols) {
  std::vector<int> row_of(a.rows(), -1), col_of(a.cols(), -1);
  for (std::size_t i = 0; i < rows.size(); ++i) row_of[rows[i]] = static_cast<int>(i);
  for (std::size_t i = 0; i < cols.size(); ++i) col_of[cols[i]] = static_cast<int>(i);
  Triplets t;
  for (int k = 0; k < a.outerSize(); ++k) {
    for (Sparse::InnerIterator it(a, k); it; ++it) {
      const int r = row_of[it.row()], c = col_of[it.col()];
      if (r >= 0 && c >= 0) t.emplace_back(r, c, it.value());
    }
  }
  Sparse out(static_cast<int>(rows.size()), static_cast<int>(cols.size()));
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

}  // namespace

void validate(const ShellModelSpec& s) {
  const std::string who = "condensation";
  domain::validate(s.outline);
  require_in_range(who, "elements_per_panel", s.elements_per_panel, 1, 50);
  require_positive(who, "max_element_length_m", s.max_element_length_m);
  const auto& ms = s.master_station_m;
  if (ms.size() < 2 || std::abs(ms.front()) > 1e-9 || std::abs(ms.back() - s.outline.length_m) > 1e-6 * s.outline.length_m) {
    throw InvalidInput(who + ": master stations must run from 0 to the aft fuselage length " + format_value(s.outline.length_m) +
                       " m (the loads model's aft fuselage stations); got " + std::to_string(ms.size()) + " stations" +
                       (ms.empty() ? "" : " from " + format_value(ms.front()) + " to " + format_value(ms.back()) + " m"));
  }
  for (std::size_t i = 1; i < ms.size(); ++i) {
    if (!(ms[i] > ms[i - 1])) {
      throw InvalidInput(who + ": master station " + std::to_string(i) + " (" + format_value(ms[i]) +
                         " m) does not follow " + format_value(ms[i - 1]) + " m");
    }
  }
  if (s.sections.empty()) throw InvalidInput(who + ": no sections");
  double covered = 0;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const auto& q = s.sections[k];
    const std::string at = "section " + std::to_string(k + 1);
    if (std::abs(q.start_m - covered) > 1e-6 || !(q.end_m > q.start_m)) {
      throw InvalidInput(who + ": " + at + " spans [" + format_value(q.start_m) + ", " + format_value(q.end_m) +
                         "] m; sections must follow each other from 0 (expected a start at " + format_value(covered) + " m)");
    }
    covered = q.end_m;
    if (static_cast<int>(q.panels.size()) != s.outline.panel_count) {
      throw InvalidInput(who + ": " + at + " has " + std::to_string(q.panels.size()) + " panels, the outline " +
                         std::to_string(s.outline.panel_count));
    }
    for (std::size_t p = 0; p < q.panels.size(); ++p) {
      const auto& e = q.panels[p];
      const std::string where = who + ": " + at + " panel " + std::to_string(p + 1);
      if (!e.a.allFinite() || !e.d.allFinite()) throw InvalidInput(where + ": A or D is not finite");
      if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(e.a).eigenvalues().minCoeff() <= 0 ||
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(e.d).eigenvalues().minCoeff() <= 0) {
        throw InvalidInput(where + ": A and D must be positive definite (A11 = " + format_value(e.a(0, 0)) +
                           " N/m, D11 = " + format_value(e.d(0, 0)) + " N m): non-physical equivalent panel");
      }
      require_positive(where, "transverse_shear_N_per_m", e.transverse_shear_N_per_m);
      require_positive(where, "mass_per_area_kg_per_m2", e.mass_per_area_kg_per_m2);
    }
    if (q.frame_mass_kg < 0 || !std::isfinite(q.frame_mass_kg)) {
      throw InvalidInput(who + ": " + at + ": frame_mass_kg = " + format_value(q.frame_mass_kg) + " must be >= 0");
    }
  }
  if (std::abs(covered - s.outline.length_m) > 1e-6 * s.outline.length_m) {
    throw InvalidInput(who + ": the sections end at " + format_value(covered) + " m, the aft fuselage at " +
                       format_value(s.outline.length_m) + " m");
  }
  if (s.retained.empty()) throw InvalidInput(who + ": no DOF kinds to retain");
  for (int id : s.retained_stations) {
    if (id < 1 || id >= static_cast<int>(ms.size())) {
      throw InvalidInput(who + ": retained station " + std::to_string(id) + " is outside [1, " +
                         std::to_string(ms.size() - 1) + "]");
    }
  }
}

std::vector<double> frequencies_hz(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (k + k.transpose()), 0.5 * (m + m.transpose()));
  if (eig.info() != Eigen::Success) throw std::runtime_error("condensation: the mass matrix is not positive definite");
  std::vector<double> f;
  for (int i = 0; i < eig.eigenvalues().size(); ++i) {
    const double l = eig.eigenvalues()(i);
    f.push_back(l > 0 ? std::sqrt(l) / (2 * M_PI) : -std::sqrt(-l) / (2 * M_PI));
  }
  return f;
}

namespace {

struct Reduced {
  Sparse k, m;
  std::vector<int> retained, condensed;
  std::vector<DofLabel> labels;
  int masters = 0;
};

Reduced reduce(const ShellModelSpec& s, const Model& model) {
  const Sparse t = rbe2_map(model, s);
  Reduced r;
  r.k = Sparse(t.transpose() * model.k * t);
  r.m = Sparse(t.transpose() * model.m * t);
  r.masters = static_cast<int>(s.master_station_m.size());
  std::vector<bool> keep(r.k.rows(), false), held(r.k.rows(), false);
  for (int p = 0; p < 6; ++p) held[p] = true;  // the root master
  for (int mst = 1; mst < r.masters; ++mst) {
    if (!s.retained_stations.empty() &&
        std::find(s.retained_stations.begin(), s.retained_stations.end(), mst) == s.retained_stations.end()) {
      continue;
    }
    for (DofKind kind : s.retained) {
      const int dof = 6 * mst + static_cast<int>(kind);
      keep[dof] = true;
      r.retained.push_back(dof);
      r.labels.push_back({mst, s.master_station_m[mst], kind});
    }
  }
  for (int i = 0; i < r.k.rows(); ++i) {
    if (!keep[i] && !held[i]) r.condensed.push_back(i);
  }
  return r;
}

}  // namespace

CondensedMatrices condense_shell(const ShellModelSpec& s) {
  validate(s);
  CondensedMatrices out;
  auto t0 = std::chrono::steady_clock::now();
  const Model model = assemble(s);
  const Reduced r = reduce(s, model);
  out.assembly_s = seconds_since(t0);
  out.size.nodes = static_cast<int>(model.position.size()) + r.masters;
  out.size.elements = model.elements;
  out.size.full_dofs = static_cast<int>(model.k.rows());
  out.size.stiffness_nonzeros = model.k.nonZeros();
  out.size.condensed_dofs = static_cast<int>(r.condensed.size());
  out.size.retained_dofs = static_cast<int>(r.retained.size());
  out.checks.structural_mass_kg = model.mass_kg;
  // The root ring follows the held root master: what is lumped there (half
  // the first bay's panels, a frame at station 0) is carried by the joint
  // with the fore fuselage and is not in the condensed M.
  out.checks.held_root_mass_kg = r.m.coeff(0, 0);

  t0 = std::chrono::steady_clock::now();
  const Sparse kss = select(r.k, r.condensed, r.condensed);
  Eigen::SimplicialLDLT<Sparse> ldlt(kss);
  // A pivot at round-off level (relative to the largest) is a mechanism too.
  const double largest = ldlt.info() == Eigen::Success ? ldlt.vectorD().cwiseAbs().maxCoeff() : 0;
  const double smallest = ldlt.info() == Eigen::Success ? ldlt.vectorD().minCoeff() : 0;
  if (ldlt.info() != Eigen::Success || smallest <= 1e-12 * largest) {
    throw std::runtime_error("condensation: the shell model is a mechanism (singular stiffness: smallest pivot " +
                             format_value(smallest) + " against " + format_value(largest) +
                             "); check the panels' properties, the drilling stiffness and the master stations");
  }
  out.factorisation_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const Eigen::MatrixXd ksm = Eigen::MatrixXd(select(r.k, r.condensed, r.retained));
  const Eigen::MatrixXd x = -ldlt.solve(ksm);  // condensed DOFs per unit retained DOF
  const Eigen::MatrixXd kmm = Eigen::MatrixXd(select(r.k, r.retained, r.retained));
  const Eigen::MatrixXd mmm = Eigen::MatrixXd(select(r.m, r.retained, r.retained));
  const Sparse mss = select(r.m, r.condensed, r.condensed);
  const Eigen::MatrixXd msm = Eigen::MatrixXd(select(r.m, r.condensed, r.retained));
  const Eigen::MatrixXd k = kmm + ksm.transpose() * x;
  const Eigen::MatrixXd mx = mss * x;
  const Eigen::MatrixXd m = mmm + msm.transpose() * x + x.transpose() * msm + x.transpose() * mx;
  out.condensation_s = seconds_since(t0);

  out.labels = r.labels;
  finish_checks(out, k, m);
  return out;
}

void finish_checks(CondensedMatrices& out, const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  out.checks.symmetry_error = (k - k.transpose()).cwiseAbs().maxCoeff() / k.cwiseAbs().maxCoeff();
  out.stiffness = 0.5 * (k + k.transpose());
  out.mass = 0.5 * (m + m.transpose());
  if (out.checks.symmetry_error > 1e-8) {
    throw std::runtime_error("condensation: the condensed stiffness is not symmetric (" +
                             format_value(out.checks.symmetry_error) + " relative)");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ek(out.stiffness);
  out.checks.min_stiffness_eigenvalue = ek.eigenvalues().minCoeff();
  out.checks.max_stiffness_eigenvalue = ek.eigenvalues().maxCoeff();
  out.checks.positive_definite = out.checks.min_stiffness_eigenvalue > 1e-12 * out.checks.max_stiffness_eigenvalue;
  if (!out.checks.positive_definite) {
    int worst = 0;
    ek.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
    const auto& l = out.labels[worst];
    throw std::runtime_error("condensation: the condensed stiffness (root held) is not positive definite; the "
                             "weakest mode is mostly " + std::string(to_string(l.kind)) + " at station " +
                             std::to_string(l.station_id) + " (" + format_value(l.station_m) + " m)");
  }
  out.checks.frequencies_hz = frequencies_hz(out.stiffness, out.mass);
  out.checks.frequencies_real = out.checks.frequencies_hz.front() >= 0;
}

ShellMesh build_mesh(const ShellModelSpec& s) {
  validate(s);
  return mesh_of(s);
}

std::vector<double> full_model_frequencies_hz(const ShellModelSpec& s, int count) {
  validate(s);
  const Model model = assemble(s);
  const Reduced r = reduce(s, model);
  // Free DOFs (everything but the held root); those with mass are kept,
  // the massless ones condensed exactly.
  std::vector<int> free = r.retained;
  free.insert(free.end(), r.condensed.begin(), r.condensed.end());
  std::vector<int> massive, massless;
  for (int d : free) (r.m.coeff(d, d) > 0 ? massive : massless).push_back(d);
  if (massive.size() > 4000) throw InvalidInput("full_model_frequencies_hz: too large for the dense oracle");
  Eigen::SimplicialLDLT<Sparse> ldlt(select(r.k, massless, massless));
  const Eigen::MatrixXd kcm = Eigen::MatrixXd(select(r.k, massless, massive));
  const Eigen::MatrixXd k = Eigen::MatrixXd(select(r.k, massive, massive)) - kcm.transpose() * ldlt.solve(kcm);
  const Eigen::MatrixXd m = Eigen::MatrixXd(select(r.m, massive, massive));
  auto f = frequencies_hz(k, m);
  f.resize(std::min<std::size_t>(f.size(), static_cast<std::size_t>(count)));
  return f;
}

}  // namespace flexmdo::condensation
