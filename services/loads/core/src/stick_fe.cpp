#include "flexmdo/loads/stick_fe.hpp"

#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseCholesky.h>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <unordered_map>

namespace flexmdo::loads {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Triplets = std::vector<Eigen::Triplet<double>>;

Matrix3d skew(const Vector3d& r) {
  Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}

// The 12 x 12 stiffness of a straight beam in its own axes (x along it, y in
// the x-v plane): axial, torsion, and bending in each plane with shear
// deformation phi = 12 E I / (k G A L^2) (0: Euler-Bernoulli).
Matrix12d local_stiffness(const BeamProperty& p, double l) {
  Matrix12d k = Matrix12d::Zero();
  const double ea = p.e_Pa * p.area_m2 / l, gj = p.g_Pa * p.j_m4 / l;
  k(0, 0) = k(6, 6) = ea;
  k(0, 6) = k(6, 0) = -ea;
  k(3, 3) = k(9, 9) = gj;
  k(3, 9) = k(9, 3) = -gj;
  // Plane 1 (v, theta_z: DOFs 1, 5, 7, 11) with I1; plane 2 (w, theta_y:
  // 2, 4, 8, 10) with I2, where the coupling terms change sign.
  struct Plane {
    int v1, r1, v2, r2;
    double i, shear_factor, sign;
  };
  for (const Plane& pl : {Plane{1, 5, 7, 11, p.i1_m4, p.k1, 1.0}, Plane{2, 4, 8, 10, p.i2_m4, p.k2, -1.0}}) {
    const double ei = p.e_Pa * pl.i;
    const double phi = pl.shear_factor > 0 ? 12 * ei / (pl.shear_factor * p.g_Pa * p.area_m2 * l * l) : 0.0;
    const double a = 12 * ei / ((1 + phi) * l * l * l), b = pl.sign * 6 * ei / ((1 + phi) * l * l);
    const double c = (4 + phi) * ei / ((1 + phi) * l), d = (2 - phi) * ei / ((1 + phi) * l);
    auto set = [&k](int i, int j, double v) { k(i, j) = k(j, i) = v; };
    set(pl.v1, pl.v1, a);
    set(pl.v2, pl.v2, a);
    set(pl.v1, pl.v2, -a);
    set(pl.v1, pl.r1, b);
    set(pl.v1, pl.r2, b);
    set(pl.v2, pl.r1, -b);
    set(pl.v2, pl.r2, -b);
    set(pl.r1, pl.r1, c);
    set(pl.r2, pl.r2, c);
    set(pl.r1, pl.r2, d);
  }
  return k;
}

// Pin flags: the released DOFs of the element (its own axes, A then B)
// carry no force, so they are condensed out of its stiffness.
Matrix12d released(const Matrix12d& k, const BeamElement& e) {
  std::vector<int> pins;
  for (char c : e.pins_a) pins.push_back(c - '1');
  for (char c : e.pins_b) pins.push_back(6 + c - '1');
  if (pins.empty()) return k;
  std::vector<int> kept;
  for (int i = 0; i < 12; ++i) if (std::find(pins.begin(), pins.end(), i) == pins.end()) kept.push_back(i);
  const int np = static_cast<int>(pins.size()), nk = static_cast<int>(kept.size());
  Eigen::MatrixXd kpp(np, np), kpk(np, nk);
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < np; ++j) kpp(i, j) = k(pins[i], pins[j]);
    for (int j = 0; j < nk; ++j) kpk(i, j) = k(pins[i], kept[j]);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kpp);
  if (lu.rank() < np) {
    throw InvalidInput(e.source.where() + ": pin flags PA = '" + e.pins_a + "', PB = '" + e.pins_b +
                       "' release the element's rigid motion (a mechanism); release fewer DOFs");
  }
  const Eigen::MatrixXd x = lu.solve(kpk);
  Matrix12d out = Matrix12d::Zero();
  for (int i = 0; i < nk; ++i) {
    for (int j = 0; j < nk; ++j) {
      double v = k(kept[i], kept[j]);
      for (int a = 0; a < np; ++a) v -= k(kept[i], pins[a]) * x(a, j);
      out(kept[i], kept[j]) = v;
    }
  }
  return out;
}

// The nodes' own DOF axes: u_basic = G u_node.
Matrix6d node_frame(const StickNode& n) {
  Matrix6d g = Matrix6d::Zero();
  g.topLeftCorner<3, 3>() = n.displacement_axes;
  g.bottomRightCorner<3, 3>() = n.displacement_axes;
  return g;
}

void add_block(Triplets& t, int row0, int col0, const Eigen::MatrixXd& b) {
  for (int i = 0; i < b.rows(); ++i) {
    for (int j = 0; j < b.cols(); ++j) {
      if (b(i, j) != 0) t.emplace_back(row0 + i, col0 + j, b(i, j));
    }
  }
}

void check_property(const BeamProperty& p) {
  const std::string where = p.source.where();
  require_positive(where, "A", p.area_m2);
  require_positive(where, "I1", p.i1_m4);
  require_positive(where, "I2", p.i2_m4);
  require_positive(where, "J", p.j_m4);
  require_positive(where + " (MAT1)", "E", p.e_Pa);
  require_positive(where + " (MAT1)", "G", p.g_Pa);
  require_in_range(where + " (MAT1)", "RHO", p.density_kg_per_m3, 0.0, 1e6);
  require_in_range(where, "NSM", p.nonstructural_mass_kg_per_m, 0.0, 1e9);
  if (p.i12_m4 != 0) {
    throw InvalidInput(where + ": I12 = " + format_value(p.i12_m4) +
                       " is not supported (give the section in its principal axes, I12 = 0)");
  }
}

}  // namespace

Eigen::Matrix<double, 6, 6> rigid_mass_about_node(const PointMass& pm) {
  const Matrix3d r = skew(pm.offset_m);
  // The centre of gravity moves with v - [r]x w: T = [I, -[r]x; 0, I].
  Matrix6d t = Matrix6d::Identity();
  t.topRightCorner<3, 3>() = -r;
  Matrix6d cg = Matrix6d::Zero();
  cg.topLeftCorner<3, 3>() = pm.mass_kg * Matrix3d::Identity();
  cg.bottomRightCorner<3, 3>() = pm.inertia_kg_m2;
  return t.transpose() * cg * t;
}

StickMatrices assemble_stick(const StickModel& model, const StickAssemblyOptions& options) {
  StickMatrices out;
  const int nn = static_cast<int>(model.nodes.size());
  if (nn == 0) throw InvalidInput(model.source + ": the model has no GRID");
  std::unordered_map<int, int> index;
  for (int i = 0; i < nn; ++i) {
    const auto& n = model.nodes[i];
    if (!index.emplace(n.id, i).second) throw InvalidInput(n.source.where() + ": GRID " + std::to_string(n.id) + " is defined twice");
    out.node_ids.push_back(n.id);
  }
  auto node_of = [&](int id, const CardSource& by, const char* field) {
    const auto it = index.find(id);
    if (it == index.end()) {
      throw InvalidInput(by.where() + ": " + field + " = " + std::to_string(id) + " is not a GRID of the model");
    }
    return it->second;
  };
  std::unordered_map<int, const BeamProperty*> property;
  for (const auto& p : model.properties) {
    check_property(p);
    if (!property.emplace(p.id, &p).second) throw InvalidInput(p.source.where() + ": property " + std::to_string(p.id) + " is defined twice");
  }
  const int nf = 6 * nn;
  Triplets kt, mt;
  for (const auto& e : model.beams) {
    const auto pit = property.find(e.property);
    if (pit == property.end()) {
      throw InvalidInput(e.source.where() + ": PID = " + std::to_string(e.property) + " has no PBAR, PBARL or PBEAM");
    }
    const BeamProperty& p = *pit->second;
    const int a = node_of(e.node_a, e.source, "GA"), b = node_of(e.node_b, e.source, "GB");
    // The element runs between its ends, each a rigid offset from its GRID.
    const Vector3d d = (model.nodes[b].position_m + e.offset_b_m) - (model.nodes[a].position_m + e.offset_a_m);
    const double l = d.norm();
    if (!(l > 0)) throw InvalidInput(e.source.where() + ": its ends are at the same point (zero length)");
    const Vector3d ex = d / l;
    Vector3d ez = ex.cross(e.orientation);
    if (ez.norm() <= 1e-9 * std::max(1.0, e.orientation.norm())) {
      throw InvalidInput(e.source.where() + ": the orientation vector is zero or along the element; give one across it");
    }
    ez.normalize();
    const Vector3d ey = ez.cross(ex);
    Matrix3d r;
    r.row(0) = ex.transpose();
    r.row(1) = ey.transpose();
    r.row(2) = ez.transpose();
    Matrix12d t = Matrix12d::Zero();
    for (int k = 0; k < 4; ++k) t.block<3, 3>(3 * k, 3 * k) = r;
    Matrix12d g = Matrix12d::Zero();
    g.topLeftCorner<6, 6>() = node_frame(model.nodes[a]);
    g.bottomRightCorner<6, 6>() = node_frame(model.nodes[b]);
    // End motion from the GRID's: u_end = u + theta x w (basic).
    Matrix12d offsets = Matrix12d::Identity();
    offsets.block<3, 3>(0, 3) = -skew(e.offset_a_m);
    offsets.block<3, 3>(6, 9) = -skew(e.offset_b_m);
    Matrix12d kl = released(local_stiffness(p, l), e);
    if (options.axial_only_elements.count(e.id) != 0) {
      // Axial terms stay as the pin flags left them (uncoupled from the rest).
      const double k00 = kl(0, 0), k06 = kl(0, 6), k66 = kl(6, 6);
      kl.setZero();
      kl(0, 0) = k00;
      kl(6, 6) = k66;
      kl(0, 6) = kl(6, 0) = k06;
    }
    const Matrix12d kb = g.transpose() * offsets.transpose() * t.transpose() * kl * t * offsets * g;
    const int at[2] = {6 * a, 6 * b};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) add_block(kt, at[i], at[j], kb.block<6, 6>(6 * i, 6 * j));
    }
    // Lumped: half the element's mass at each end (on the GRID's
    // translations; a rigid mass about it where the end is offset).
    const double half = 0.5 * (p.density_kg_per_m3 * p.area_m2 + p.nonstructural_mass_kg_per_m) * l;
    const Vector3d end_offset[2] = {e.offset_a_m, e.offset_b_m};
    const int end_node[2] = {a, b};
    for (int i = 0; i < 2; ++i) {
      if (end_offset[i].isZero(0.0)) {
        for (int c = 0; c < 3; ++c) mt.emplace_back(at[i] + c, at[i] + c, half);
      } else {
        PointMass end;
        end.mass_kg = half;
        end.offset_m = end_offset[i];
        const Matrix6d gn = node_frame(model.nodes[end_node[i]]);
        add_block(mt, at[i], at[i], gn.transpose() * rigid_mass_about_node(end) * gn);
      }
    }
    out.total_mass_kg += 2 * half;
  }
  for (const auto& mm : model.mass_matrices) {
    const int n = node_of(mm.node, mm.source, "G");
    const Matrix6d g = node_frame(model.nodes[n]);
    add_block(mt, 6 * n, 6 * n, g.transpose() * mm.mass * g);
    out.total_mass_kg += mm.mass.topLeftCorner<3, 3>().trace() / 3;
  }
  for (const auto& pm : model.masses) {
    const int n = node_of(pm.node, pm.source, "G");
    require_in_range(pm.source.where(), "M", pm.mass_kg, 0.0, 1e9);
    const Matrix6d g = node_frame(model.nodes[n]);
    add_block(mt, 6 * n, 6 * n, g.transpose() * rigid_mass_about_node(pm) * g);
    out.total_mass_kg += pm.mass_kg;
  }
  Eigen::SparseMatrix<double> kf(nf, nf), mf(nf, nf);
  kf.setFromTriplets(kt.begin(), kt.end());
  mf.setFromTriplets(mt.begin(), mt.end());

  // Constraints and rigid links: each full DOF is free, held, or follows
  // another node; the free ones are the model's DOFs q, u = T q.
  enum class Kind { Free, Held, Dependent };
  std::vector<Kind> kind(nf, Kind::Free);
  struct Link {
    int independent = 0;
    Eigen::Matrix<double, 1, 6> row;  // over the independent node's 6 full DOFs
    const CardSource* source = nullptr;
  };
  std::vector<std::optional<Link>> link(nf);
  auto components_of = [](const std::string& c, const CardSource& by) {
    std::vector<int> list;
    for (char ch : c) {
      if (ch < '1' || ch > '6') {
        throw InvalidInput(by.where() + ": components = '" + c + "' must be digits 1 to 6 (e.g. 123456)");
      }
      list.push_back(ch - '1');
    }
    return list;
  };
  for (const auto& c : model.constraints) {
    for (int id : c.nodes) {
      const int n = node_of(id, c.source, "G");
      for (int k : components_of(c.components, c.source)) kind[6 * n + k] = Kind::Held;
    }
  }
  for (const auto& rl : model.rigid_links) {
    const int i = node_of(rl.independent, rl.source, "GN");
    const auto& ni = model.nodes[i];
    for (int id : rl.dependent) {
      const int dn = node_of(id, rl.source, "GM");
      if (dn == i) throw InvalidInput(rl.source.where() + ": GM = " + std::to_string(id) + " is its own independent node");
      const auto& nd = model.nodes[dn];
      Eigen::Matrix<double, 6, 6> rows = Eigen::Matrix<double, 6, 6>::Zero();
      const Vector3d r = nd.position_m - ni.position_m;
      rows.topLeftCorner<3, 3>() = nd.displacement_axes.transpose() * ni.displacement_axes;
      rows.topRightCorner<3, 3>() = -nd.displacement_axes.transpose() * skew(r) * ni.displacement_axes;
      rows.bottomRightCorner<3, 3>() = nd.displacement_axes.transpose() * ni.displacement_axes;
      for (int k : components_of(rl.components, rl.source)) {
        const int dof = 6 * dn + k;
        if (kind[dof] == Kind::Held) {
          throw InvalidInput(rl.source.where() + ": component " + std::to_string(k + 1) + " of GRID " + std::to_string(id) +
                             " is held by an SPC1 and dependent here; a DOF is one or the other");
        }
        if (kind[dof] == Kind::Dependent) {
          throw InvalidInput(rl.source.where() + ": component " + std::to_string(k + 1) + " of GRID " + std::to_string(id) +
                             " is dependent in " + link[dof]->source->card + " already");
        }
        kind[dof] = Kind::Dependent;
        link[dof] = Link{i, rows.row(k), &rl.source};
      }
    }
  }
  // GRIDs nothing uses take no part (their DOFs are held out of the model).
  std::vector<char> used(nn, 0);
  for (const auto& e : model.beams) used[index.at(e.node_a)] = used[index.at(e.node_b)] = 1;
  for (const auto& pm : model.masses) used[index.at(pm.node)] = 1;
  for (const auto& mm : model.mass_matrices) used[index.at(mm.node)] = 1;
  for (const auto& rl : model.rigid_links) {
    used[index.at(rl.independent)] = 1;
    for (int id : rl.dependent) used[index.at(id)] = 1;
  }
  for (int i = 0; i < nn; ++i) {
    if (used[i]) continue;
    out.unused_nodes.push_back(out.node_ids[i]);
    for (int k = 0; k < 6; ++k) kind[6 * i + k] = Kind::Held;
  }
  std::vector<int> q_of(nf, -1);
  for (int d = 0; d < nf; ++d) {
    if (kind[d] != Kind::Free) continue;
    q_of[d] = static_cast<int>(out.dofs.size());
    out.dofs.push_back({out.node_ids[d / 6], d % 6 + 1});
  }
  // Rows of T, a dependent DOF through its independent node (chains resolved).
  std::vector<std::optional<Eigen::SparseVector<double>>> expr(nf);
  std::vector<char> visiting(nf, 0);
  const int nq = static_cast<int>(out.dofs.size());
  std::function<const Eigen::SparseVector<double>&(int)> row_of = [&](int d) -> const Eigen::SparseVector<double>& {
    if (expr[d]) return *expr[d];
    Eigen::SparseVector<double> v(nq);
    if (kind[d] == Kind::Free) {
      v.insert(q_of[d]) = 1.0;
    } else if (kind[d] == Kind::Dependent) {
      if (visiting[d]) throw InvalidInput(link[d]->source->where() + ": rigid links form a loop");
      visiting[d] = 1;
      const Link& l = *link[d];
      for (int k = 0; k < 6; ++k) {
        if (l.row(k) != 0) v += l.row(k) * row_of(6 * l.independent + k);
      }
      visiting[d] = 0;
    }
    expr[d] = v;
    return *expr[d];
  };
  Triplets tt;
  for (int d = 0; d < nf; ++d) {
    for (Eigen::SparseVector<double>::InnerIterator it(row_of(d)); it; ++it) tt.emplace_back(d, it.index(), it.value());
  }
  out.expansion.resize(nf, nq);
  out.expansion.setFromTriplets(tt.begin(), tt.end());
  const Eigen::SparseMatrix<double> tt_t = out.expansion.transpose();
  out.stiffness = tt_t * kf * out.expansion;
  out.mass = tt_t * mf * out.expansion;
  out.stiffness.prune(0.0);
  out.mass.prune(0.0);
  out.full_stiffness = std::move(kf);
  out.full_mass = std::move(mf);
  return out;
}

Eigen::VectorXd stick_static_response(const StickMatrices& m, const Eigen::VectorXd& full_load) {
  if (full_load.size() != m.expansion.rows()) {
    throw InvalidInput("stick model: the load has " + std::to_string(full_load.size()) + " entries; the model has " +
                       std::to_string(m.expansion.rows()) + " full DOFs (6 per node)");
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m.stiffness);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0).any()) {
    throw InvalidInput("stick model: the stiffness is singular (a free model or a mechanism): hold it with SPC1");
  }
  const Eigen::VectorXd q = ldlt.solve(m.expansion.transpose() * full_load);
  return m.expansion * q;
}

StickModes stick_modes(const StickMatrices& m, int count) {
  const int n = static_cast<int>(m.dofs.size());
  require_in_range("stick model modes", "count", count, 1, std::max(1, n - 1));
  // A shift a little below zero keeps K - sigma M positive definite for a
  // free model (rigid modes at 0) and leaves the lowest modes nearest it.
  double kscale = 0, mscale = 0;
  for (int i = 0; i < n; ++i) {
    kscale = std::max(kscale, m.stiffness.coeff(i, i));
    mscale = std::max(mscale, m.mass.coeff(i, i));
  }
  if (!(mscale > 0)) throw InvalidInput("stick model: the model has no mass");
  const double sigma = -1e-6 * kscale / mscale;
  // M x = nu (K - sigma M) x, nu = 1 / (lambda - sigma): the largest nu are
  // the lowest modes. K - sigma M is positive definite (a free model's
  // rigid modes included), M only semi-definite (massless rotations): the
  // massless DOFs give nu = 0, never among the largest, and need no
  // condensation (lumped beams carry no rotary inertia).
  const Eigen::SparseMatrix<double> shifted = m.stiffness - sigma * m.mass;
  // A DOF with neither stiffness nor mass (a rotation freed by a rigid
  // link's components, say) has no mode: name it rather than fail in the solver.
  for (int i = 0; i < n; ++i) {
    if (shifted.coeff(i, i) <= 1e-12 * kscale) {
      throw InvalidInput("stick model: GRID " + std::to_string(m.dofs[i].node) + " component " +
                         std::to_string(m.dofs[i].component) +
                         " has neither stiffness nor mass (a mechanism): connect it, give it mass, or hold it with SPC1");
    }
  }
  using Op = Spectra::SparseSymMatProd<double>;
  using BOp = Spectra::SparseCholesky<double>;
  Op op(m.mass);
  BOp bop(shifted);
  if (bop.info() != Spectra::CompInfo::Successful) {
    throw InvalidInput("stick model: K - sigma M is not positive definite (a mechanism: a node or DOF without stiffness?)");
  }
  const int ncv = std::min(n, std::max(2 * count + 1, count + 20));
  Spectra::SymGEigsSolver<Op, BOp, Spectra::GEigsMode::Cholesky> solver(op, bop, count, ncv);
  solver.init();
  solver.compute(Spectra::SortRule::LargestAlge, 1000, 1e-10);
  if (solver.info() != Spectra::CompInfo::Successful) {
    throw std::runtime_error("stick model: the eigensolver did not converge for the lowest " + std::to_string(count) +
                             " modes");
  }
  const Eigen::VectorXd nu = solver.eigenvalues();
  Eigen::VectorXd lambda(nu.size());
  for (int i = 0; i < nu.size(); ++i) lambda[i] = sigma + 1.0 / nu[i];
  Eigen::MatrixXd x = solver.eigenvectors();
  for (int i = 0; i < x.cols(); ++i) x.col(i) /= std::sqrt(x.col(i).dot(m.mass * x.col(i)));  // mass-normalised
  std::vector<int> order(lambda.size());
  for (int i = 0; i < lambda.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda[a] < lambda[b]; });
  StickModes out;
  out.shapes.resize(m.expansion.rows(), lambda.size());
  for (int k = 0; k < lambda.size(); ++k) {
    out.frequencies_hz.push_back(std::sqrt(std::max(0.0, lambda[order[k]])) / (2 * M_PI));
    out.shapes.col(k) = m.expansion * x.col(order[k]);
  }
  return out;
}

}  // namespace flexmdo::loads
