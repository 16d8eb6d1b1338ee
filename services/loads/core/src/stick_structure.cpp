// LinearModel's structure from a Nastran stick model (Aircraft::stick):
// the deck's 3-D beam elements, lumped and rigid masses and rigid links
// (assemble_stick), held at the reference GRID to the body frame, in place
// of the case-file beams' springs and sections. The beams are chains of its
// GRIDs: the aerodynamic stages ride on their nodes' kinematics as on any
// beam's, and the loads at a cut are the spring forces the part outboard of
// it passes across (docs/loads.md, "Nastran aircraft").
#include "flexmdo/loads/structure.hpp"

#include "structure_assembly.hpp"

#include "flexmdo/loads/gust.hpp"
#include "flexmdo/util/errors.hpp"

#include <deque>
#include <set>
#include <unordered_map>

namespace flexmdo::loads {

namespace {

Eigen::Matrix<double, 6, 6> node_axes(const StickNode& n) {
  Eigen::Matrix<double, 6, 6> g = Eigen::Matrix<double, 6, 6>::Zero();
  g.topLeftCorner<3, 3>() = n.displacement_axes;
  g.bottomRightCorner<3, 3>() = n.displacement_axes;
  return g;
}

const char* const kComponent[6] = {"T1", "T2", "T3", "R1", "R2", "R3"};

// A matrix on the deck's DOFs as a dense one on the model's (the reference
// GRID's DOFs, held, left out).
Eigen::MatrixXd on_model_dofs(const Eigen::SparseMatrix<double>& k, const std::vector<int>& column, int n) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < k.outerSize(); ++c) {
    const int mc = column[c];
    if (mc < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, c); it; ++it) {
      const int mr = column[it.row()];
      if (mr >= 0) out(mr, mc) += it.value();
    }
  }
  return out;
}

}  // namespace

// The DOFs: 5 rigid, then every free DOF of the deck but the reference GRID's.
void LinearModel::stick_number_dofs(Assembly& ws) {
  const StickStructure& st = *aircraft_.stick;
  const auto& beams = aircraft_.beams;
  // The aft chain's elements (between its consecutive GRIDs): an override
  // of the aft fuselage replaces their bending, shear and torsion, and they
  // keep their E A, which the override (no axial DOF) does not give.
  ws.fe = assemble_stick(st.model);
  if (ws.aft >= 0) {
    StickAssemblyOptions axial_only;
    const auto& g = beams[ws.aft].grids;
    std::set<std::pair<int, int>> pairs;
    for (std::size_t i = 0; i + 1 < g.size(); ++i) pairs.insert(std::minmax(g[i], g[i + 1]));
    for (const auto& e : st.model.beams) {
      if (pairs.count(std::minmax(e.node_a, e.node_b)) != 0) axial_only.axial_only_elements.insert(e.id);
    }
    StickMatrices rest = assemble_stick(st.model, axial_only);
    ws.fe_aft_springs = ws.fe.stiffness - rest.stiffness;
    if (ws.overridden) ws.fe = std::move(rest);
  }
  const auto& fe = ws.fe;
  const int nn = static_cast<int>(fe.node_ids.size());
  std::unordered_map<int, int> index;
  for (int i = 0; i < nn; ++i) index[fe.node_ids[i]] = i;
  auto node_of = [&](int id, const std::string& where) {
    const auto it = index.find(id);
    if (it == index.end()) throw InvalidInput(where + " = " + std::to_string(id) + " is not a GRID of " + st.model.source);
    return it->second;
  };
  const int ref = node_of(st.reference_grid, "reference_grid");
  int ref_dofs = 0;
  for (const auto& d : fe.dofs) ref_dofs += d.node == st.reference_grid ? 1 : 0;
  if (ref_dofs != 6) {
    throw InvalidInput("reference_grid = " + std::to_string(st.reference_grid) + " has " + std::to_string(ref_dofs) +
                       " free DOFs in " + st.model.source + "; it is held to the body frame in all 6, so none may be "
                       "constrained, dependent in a rigid link or unused");
  }
  ws.fe_chain.assign(nn, {-1, -1});
  for (int b = 0; b < ws.nb; ++b) {
    for (std::size_t i = 0; i < beams[b].grids.size(); ++i) {
      const int n = node_of(beams[b].grids[i], "beams[" + std::to_string(b) + "] '" + beams[b].name + "' grids[" +
                                                   std::to_string(i) + "]");
      if (ws.fe_chain[n].first < 0) ws.fe_chain[n] = {b, static_cast<int>(i)};
    }
  }
  // A GRID off every chain (an engine, a pylon) counts with the nearest chain node.
  std::vector<std::pair<int, int>> owner = ws.fe_chain;
  for (int n = 0; n < nn; ++n) {
    if (owner[n].first >= 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int m = 0; m < nn; ++m) {
      if (ws.fe_chain[m].first < 0) continue;
      const double d = (st.model.nodes[n].position_m - st.model.nodes[m].position_m).norm();
      if (d < best) {
        best = d;
        owner[n] = ws.fe_chain[m];
      }
    }
  }
  ws.add_rigid_dofs();
  ws.first_dof.assign(ws.nb, {});
  ws.fe_column.assign(fe.dofs.size(), -1);
  for (std::size_t k = 0; k < fe.dofs.size(); ++k) {
    const int n = index.at(fe.dofs[k].node);
    if (n == ref) continue;
    if (owner[n].first < 0) throw InvalidInput("the aircraft's beams list no GRID of " + st.model.source);
    const int c = fe.dofs[k].component - 1;
    const Vector3d axis = st.model.nodes[n].displacement_axes.col(c % 3);
    const auto [b, i] = owner[n];
    const std::size_t ns = beams[b].sections.size();
    const Vector3d along = ws.frames[b][std::min<std::size_t>(i, ns - 2)].d;
    DofType type = DofType::Translation;
    if (c >= 3) type = std::abs(axis.dot(along)) > 0.7 ? DofType::Torsion : DofType::Slope;
    ws.fe_column[k] = static_cast<int>(ws.full.size());
    ws.full.push_back({type, b, i, axis, "GRID " + std::to_string(fe.dofs[k].node) + "/" + kComponent[c]});
  }
  ws.n = static_cast<int>(ws.full.size());
}

// Every GRID's elastic kinematics from the deck's u = T q, in body axes.
void LinearModel::stick_node_kinematics(Assembly& ws) {
  const StickStructure& st = *aircraft_.stick;
  const auto& fe = ws.fe;
  const int nn = static_cast<int>(fe.node_ids.size());
  ws.fe_jel.assign(nn, MatrixXd::Zero(6, ws.n));
  for (int c = 0; c < fe.expansion.outerSize(); ++c) {
    const int col = ws.fe_column[c];
    if (col < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(fe.expansion, c); it; ++it) {
      ws.fe_jel[it.row() / 6](it.row() % 6, col) += it.value();
    }
  }
  ws.fe_pos.clear();
  for (int n = 0; n < nn; ++n) {
    ws.fe_jel[n] = node_axes(st.model.nodes[n]) * ws.fe_jel[n];
    ws.fe_pos.push_back(st.model.nodes[n].position_m);
    node_position_.push_back(ws.fe_pos.back());
  }
  ws.node_count = nn;
  ws.parent.assign(ws.nb, {});
  ws.jel.assign(ws.nb, {});
  ws.pos.assign(ws.nb, {});
  ws.node_id.assign(ws.nb, {});
  std::unordered_map<int, int> index;
  for (int i = 0; i < nn; ++i) index[fe.node_ids[i]] = i;
  for (int b = 0; b < ws.nb; ++b) {
    const Beam& beam = aircraft_.beams[b];
    for (std::size_t i = 0; i < beam.grids.size(); ++i) {
      const int n = index.at(beam.grids[i]);
      if ((beam.reference_axis_m[i] - ws.fe_pos[n]).norm() > 1e-9 * (1 + ws.fe_pos[n].norm())) {
        throw InvalidInput("beams[" + std::to_string(b) + "] '" + beam.name + "': reference_axis_m[" + std::to_string(i) +
                           "] is not at GRID " + std::to_string(beam.grids[i]) + " of the chain; a Nastran chain's "
                           "axis runs through its GRIDs");
      }
      ws.jel[b].push_back(ws.fe_jel[n]);
      ws.pos[b].push_back(ws.fe_pos[n]);
      ws.node_id[b].push_back(n);
    }
  }
}

// The deck's stiffness; the cuts along every chain, the part outboard of
// each, and its load recovery: the spring forces of that part's GRIDs,
// summed about the cut.
void LinearModel::stick_stiffness(Assembly& ws) {
  const StickStructure& st = *aircraft_.stick;
  const auto& beams = aircraft_.beams;
  const auto& fe = ws.fe;
  const int nn = static_cast<int>(fe.node_ids.size());
  ws.kfull = on_model_dofs(fe.stiffness, ws.fe_column, ws.n);
  for (int b = 0; b < ws.nb; ++b) {
    const std::size_t ns = beams[b].sections.size();
    for (std::size_t i = 0; i < ns; ++i) {
      LoadStation s;
      s.beam = b;
      s.node = static_cast<int>(i);
      s.station_m = beams[b].sections[i].station_m;
      s.position_m = ws.pos[b][i];
      if (!is_fuselage(beams[b].role)) {
        const Frame& f = ws.frames[b][std::min(i, ns - 2)];
        s.axes << f.d, f.e2, f.e3;
      }
      stations_.push_back(s);
    }
  }
  // Connectivity: elements and rigid links.
  std::unordered_map<int, int> index;
  for (int i = 0; i < nn; ++i) index[fe.node_ids[i]] = i;
  std::vector<std::vector<int>> next(nn);
  auto join = [&](int a, int b) {
    next[a].push_back(b);
    next[b].push_back(a);
  };
  std::set<std::pair<int, int>> elements;  // the node pairs an element joins, lower index first
  for (const auto& e : st.model.beams) {
    const int a = index.at(e.node_a), b = index.at(e.node_b);
    join(a, b);
    elements.insert({std::min(a, b), std::max(a, b)});
  }
  // The node pairs a rigid link joins (its independent and each dependent,
  // and the dependents of one link among themselves), lower index first.
  std::set<std::pair<int, int>> links;
  for (const auto& r : st.model.rigid_links) {
    std::vector<int> g = {index.at(r.independent)};
    for (int d : r.dependent) {
      join(g.front(), index.at(d));
      g.push_back(index.at(d));
    }
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::size_t j = i + 1; j < g.size(); ++j) links.insert(std::minmax(g[i], g[j]));
  }
  const int ref = index.at(st.reference_grid);
  // K T on the full DOFs in body axes: the spring force at each GRID.
  const Eigen::SparseMatrix<double> kt_sparse = fe.full_stiffness * fe.expansion;
  MatrixXd kt = MatrixXd::Zero(6 * nn, ws.n);
  for (int c = 0; c < kt_sparse.outerSize(); ++c) {
    const int mc = ws.fe_column[c];
    if (mc < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(kt_sparse, c); it; ++it) kt(it.row(), mc) += it.value();
  }
  for (int n = 0; n < nn; ++n) kt.middleRows(6 * n, 6) = node_axes(st.model.nodes[n]) * kt.middleRows(6 * n, 6);
  stick_aft_fuselage(ws, kt);

  outboard_.assign(stations_.size(), std::vector<char>(nn, 0));
  ws.lrfull = MatrixXd::Zero(6 * static_cast<int>(stations_.size()), ws.n);
  int station = 0;
  for (int b = 0; b < ws.nb; ++b) {
    const auto& grids = beams[b].grids;
    for (std::size_t i = 0; i + 1 < grids.size(); ++i, ++station) {
      const int a = index.at(grids[i]), c = index.at(grids[i + 1]);
      const std::string cut = "beams[" + std::to_string(b) + "] '" + beams[b].name + "': the cut between GRID " +
                              std::to_string(grids[i]) + " and GRID " + std::to_string(grids[i + 1]);
      if (elements.count(std::minmax(a, c)) == 0 && links.count(std::minmax(a, c)) == 0) {
        throw InvalidInput(cut + ": no CBAR, CBEAM or RBE2 joins them; consecutive GRIDs of a chain are an "
                           "element's ends, or rigidly linked");
      }
      // The outboard part: everything reached from the next GRID without
      // passing this one; the reference GRID (the frame) must not be in it.
      std::vector<char>& out = outboard_[station];
      std::deque<int> todo = {c};
      out[c] = 1;
      while (!todo.empty()) {
        const int n = todo.front();
        todo.pop_front();
        for (int m : next[n]) {
          if (m == a || out[m]) continue;
          out[m] = 1;
          todo.push_back(m);
        }
      }
      if (out[ref]) {
        throw InvalidInput(cut + " does not split the model: the part beyond it reaches the reference GRID " +
                           std::to_string(st.reference_grid) + " by another path; a chain runs from the frame outward "
                           "and its cuts must separate what lies beyond");
      }
      // A rigid link across the cut (from this GRID to the part beyond)
      // carries a force no spring shows: that cut's loads are by force summation.
      for (int m = 0; m < nn && !stations_[station].by_force_summation; ++m) {
        if (out[m] && links.count(std::minmax(a, m)) != 0) stations_[station].by_force_summation = true;
      }
      MatrixXd force = MatrixXd::Zero(3, ws.n), moment = MatrixXd::Zero(3, ws.n);
      for (int n = 0; n < nn; ++n) {
        if (!out[n]) continue;
        const MatrixXd f = kt.middleRows(6 * n, 3);
        force += f;
        moment += kt.middleRows(6 * n + 3, 3) + skew(ws.fe_pos[n] - stations_[station].position_m) * f;
      }
      ws.lrfull.block(6 * station, 0, 3, ws.n) = stations_[station].axes.transpose() * force;
      ws.lrfull.block(6 * station + 3, 0, 3, ws.n) = stations_[station].axes.transpose() * moment;
    }
    ++station;  // the tip station carries no load
  }
}

// The aft chain's own springs in the override layout (stations 1 .. n-1 x
// TY, TZ, RX, RY, RZ at its GRIDs, root held). With an override, its
// stiffness acts on the GRIDs' motion relative to the root GRID's rigid
// motion (self-equilibrated), and `spring_forces` (6 per GRID, body axes)
// gets the forces it puts on each labelled GRID and their reaction at the root.
void LinearModel::stick_aft_fuselage(Assembly& ws, MatrixXd& spring_forces) {
  if (ws.aft < 0) return;
  const auto& beams = aircraft_.beams;
  const Beam& aft = beams[ws.aft];
  own_aft_.source = "Nastran bulk data";
  for (std::size_t i = 1; i < aft.sections.size(); ++i) {
    for (DofKind k : kAftLayout) own_aft_.labels.push_back({static_cast<int>(i), aft.sections[i].station_m, k});
  }
  if (ws.overridden) {
    // Each labelled GRID: 6 independent DOFs of its own, so the labels are its motion.
    std::unordered_map<int, int> free_dofs;
    for (const auto& d : ws.fe.dofs) ++free_dofs[d.node];
    std::set<int> dependent;
    for (const auto& r : aircraft_.stick->model.rigid_links) dependent.insert(r.dependent.begin(), r.dependent.end());
    for (std::size_t i = 1; i < aft.grids.size(); ++i) {
      const int id = aft.grids[i];
      if (free_dofs[id] != 6 || dependent.count(id) != 0) {
        throw InvalidInput("aft_fuselage_override: GRID " + std::to_string(id) + " of beam '" + aft.name + "' (grids[" +
                           std::to_string(i) + "]) is " + (dependent.count(id) != 0 ? "dependent in an RBE2" : "constrained") +
                           "; the override's labels are the motion of its GRIDs after the root, each with its 6 DOFs "
                           "free and independent");
      }
    }
  }
  const MatrixXd kaft = on_model_dofs(ws.fe_aft_springs, ws.fe_column, ws.n);
  const MatrixXd rows = ws.label_rows(own_aft_.labels, Assembly::LabelMotion::Elastic);
  own_aft_.stiffness = rows * kaft * rows.transpose();
  if (!ws.overridden) return;
  const auto& ov = *aircraft_.aft_fuselage_override;
  const MatrixXd rel_rows = ws.label_rows(ov.labels, Assembly::LabelMotion::RelativeToRoot);
  const MatrixXd ksym = 0.5 * (ov.stiffness + ov.stiffness.transpose());
  ws.kov_full = rel_rows.transpose() * ksym * rel_rows;
  ws.kfull += ws.kov_full;
  const MatrixXd g = ksym * rel_rows;  // the spring force on each label
  const int root = ws.node_id[ws.aft][0];
  for (std::size_t k = 0; k < ov.labels.size(); ++k) {
    const auto& l = ov.labels[k];
    const int node = ws.node_id[ws.aft][l.station_id];
    const Vector3d axis = label_axis(l.kind);
    const MatrixXd f = axis * g.row(static_cast<int>(k));
    const int part = label_is_rotation(l.kind) ? 3 : 0;
    spring_forces.middleRows(6 * node + part, 3) += f;
    spring_forces.middleRows(6 * root + part, 3) -= f;
    if (part == 0) spring_forces.middleRows(6 * root + 3, 3) -= skew(ws.fe_pos[node] - ws.fe_pos[root]) * f;
  }
}

// Each GRID's masses (lumped and rigid, about the GRID) with their full
// kinematics, their gravity, and the same for force summation.
void LinearModel::stick_mass(Assembly& ws) {
  const StickStructure& st = *aircraft_.stick;
  const auto& fe = ws.fe;
  const int nn = static_cast<int>(fe.node_ids.size());
  ws.mfull = MatrixXd::Zero(ws.n, ws.n);
  ws.q0full = Eigen::VectorXd::Zero(ws.n);
  // The aft chain's GRIDs after its root: their masses are the aft
  // fuselage's own (label layout), which an override's mass replaces.
  std::vector<char> aft_node(nn, 0);
  if (ws.aft >= 0) {
    for (std::size_t i = 1; i < ws.node_id[ws.aft].size(); ++i) aft_node[ws.node_id[ws.aft][i]] = 1;
  }
  MatrixXd maft = MatrixXd::Zero(ws.n, ws.n);
  std::vector<Eigen::Matrix<double, 6, 6>> blocks(nn, Eigen::Matrix<double, 6, 6>::Zero());  // block diagonal
  for (int c = 0; c < fe.full_mass.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(fe.full_mass, c); it; ++it) {
      if (it.row() / 6 == c / 6) blocks[c / 6](it.row() % 6, c % 6) += it.value();
    }
  }
  for (int n = 0; n < nn; ++n) {
    const Eigen::Matrix<double, 6, 6> g = node_axes(st.model.nodes[n]);
    const Eigen::Matrix<double, 6, 6> body = g * blocks[n] * g.transpose();
    if (body.cwiseAbs().maxCoeff() == 0) continue;
    if (aft_node[n]) {
      maft += ws.fe_jel[n].transpose() * body * ws.fe_jel[n];
      if (ws.overridden) continue;
    }
    const MatrixXd j = rigid_kinematics(ws.fe_pos[n], ws.n) + ws.fe_jel[n];
    ws.mfull += j.transpose() * body * j;
    inertia_.push_back({n, Vector3d::Zero(), body, j});
    Eigen::Matrix<double, 6, 1> gravity = Eigen::Matrix<double, 6, 1>::Zero();
    gravity(2) = -kGravity_m_per_s2;
    const Eigen::Matrix<double, 6, 1> wrench = body * gravity;  // weight, and its moment about the GRID
    ws.q0full += j.transpose() * wrench;
    mass_kg_ += body(0, 0);
    NodalApplication app;
    app.node = n;
    app.force0 = wrench.head<3>();
    app.moment0 = wrench.tail<3>();
    applications_.push_back(app);
  }
  if (ws.aft >= 0) {
    const MatrixXd rows = ws.label_rows(own_aft_.labels, Assembly::LabelMotion::Elastic);
    own_aft_.mass = rows * maft * rows.transpose();
  }
  if (ws.overridden) {
    add_override_mass(ws);
    // The override has no axial DOF, but the deck's aft GRIDs move along x
    // (with an elastic root, or off the pitch axis): each carries the
    // override's heave mass of its station (its TZ rows' sum, what a rigid
    // heave of the labels gives) along x too, as a rigid body would.
    const auto& ov = *aircraft_.aft_fuselage_override;
    std::vector<double> heave(aircraft_.beams[ws.aft].sections.size(), 0.0);
    for (std::size_t r = 0; r < ov.labels.size(); ++r) {
      if (ov.labels[r].kind != DofKind::TranslationZ) continue;
      for (std::size_t c = 0; c < ov.labels.size(); ++c) {
        if (ov.labels[c].kind == DofKind::TranslationZ) heave[ov.labels[r].station_id] += 0.5 * (ov.mass(r, c) + ov.mass(c, r));
      }
    }
    for (std::size_t i = 1; i < heave.size(); ++i) {
      if (!(heave[i] > 0)) continue;
      const int n = ws.node_id[ws.aft][i];
      Eigen::Matrix<double, 6, 6> body = Eigen::Matrix<double, 6, 6>::Zero();
      body(0, 0) = heave[i];
      const MatrixXd j = rigid_kinematics(ws.fe_pos[n], ws.n) + ws.fe_jel[n];
      ws.mfull += j.transpose() * body * j;
      inertia_.push_back({n, Vector3d::Zero(), body, j});
    }
  }
  weight_N_ = mass_kg_ * kGravity_m_per_s2;
}


// Per GRID, its free DOFs' mass block: where it is singular (a rotation
// without rotary inertia about some axis, a massless GRID), the block's
// eigenvectors become the GRID's coordinates, so the massless directions
// are coordinates of their own, condensed exactly like a slope. A block
// without translation-rotation coupling is turned in its translation and
// rotation parts separately, and a part of full rank not at all.
void LinearModel::stick_mass_axes(const Assembly& ws, MatrixXd& basis, std::vector<DofInfo>& info) const {
  const auto& fe = ws.fe;
  std::unordered_map<int, std::vector<int>> columns;  // GRID id -> model columns
  std::vector<int> order;
  for (std::size_t k = 0; k < fe.dofs.size(); ++k) {
    if (ws.fe_column[k] < 0) continue;
    auto& c = columns[fe.dofs[k].node];
    if (c.empty()) order.push_back(fe.dofs[k].node);
    c.push_back(ws.fe_column[k]);
  }
  const double scale = ws.mfull.cwiseAbs().maxCoeff();
  basis = MatrixXd::Identity(ws.n, ws.n);
  for (int id : order) {
    const auto& cols = columns[id];
    auto turn = [&](const std::vector<int>& part) {
      const int m = static_cast<int>(part.size());
      if (m == 0) return;
      MatrixXd block(m, m);
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b) block(a, b) = ws.mfull(part[a], part[b]);
      Eigen::SelfAdjointEigenSolver<MatrixXd> es(block);
      if (es.eigenvalues().minCoeff() > 1e-12 * scale) return;  // full rank: the DOFs as they are
      const MatrixXd v = es.eigenvectors();
      for (int j = 0; j < m; ++j) {
        Vector3d translation = Vector3d::Zero(), rotation = Vector3d::Zero();
        for (int a = 0; a < m; ++a) {
          basis(part[a], part[j]) = 0;
          const DofInfo& d = ws.full[part[a]];
          (d.type == DofType::Translation ? translation : rotation) += v(a, j) * d.axis;
        }
        for (int a = 0; a < m; ++a) basis(part[a], part[j]) = v(a, j);
        DofInfo& d = info[part[j]];
        const bool moves = translation.norm() >= rotation.norm();
        d.axis = (moves ? translation : rotation).normalized();
        const std::size_t ns = aircraft_.beams[d.beam].sections.size();
        const Vector3d along = ws.frames[d.beam][std::min<std::size_t>(d.node, ns - 2)].d;
        d.type = moves ? DofType::Translation : (std::abs(d.axis.dot(along)) > 0.7 ? DofType::Torsion : DofType::Slope);
        d.label = "GRID " + std::to_string(id) + (moves ? "/T(" : "/R(") + format_value(d.axis.x()) + ", " +
                  format_value(d.axis.y()) + ", " + format_value(d.axis.z()) + ")";
      }
    };
    std::vector<int> translations, rotations;
    for (int c : cols) (ws.full[c].type == DofType::Translation ? translations : rotations).push_back(c);
    double coupling = 0;
    for (int a : translations)
      for (int b : rotations) coupling = std::max(coupling, std::abs(ws.mfull(a, b)));
    if (coupling <= 1e-12 * scale) {
      turn(translations);
      turn(rotations);
    } else {
      turn(cols);
    }
  }
}

}  // namespace flexmdo::loads
