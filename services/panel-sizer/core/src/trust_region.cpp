#include "flexmdo/panel/trust_region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmdo::panel {

namespace {

double dot(const Vector3& a, const Vector3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The point where three planes r_i . x = s_i meet (Cramer); false when
// they are (nearly) parallel.
bool meet(const Vector3& r0, const Vector3& r1, const Vector3& r2, double s0, double s1, double s2, Vector3& x) {
  const Vector3 c0{r1[1] * r2[2] - r1[2] * r2[1], r1[2] * r2[0] - r1[0] * r2[2], r1[0] * r2[1] - r1[1] * r2[0]};
  const double det = dot(r0, c0);
  const double size = std::sqrt(dot(r0, r0) * dot(r1, r1) * dot(r2, r2));
  if (!(std::abs(det) > 1e-12 * size)) return false;
  // x = (s0 (r1 x r2) + s1 (r2 x r0) + s2 (r0 x r1)) / det
  const Vector3 c1{r2[1] * r0[2] - r2[2] * r0[1], r2[2] * r0[0] - r2[0] * r0[2], r2[0] * r0[1] - r2[1] * r0[0]};
  const Vector3 c2{r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2], r0[0] * r1[1] - r0[1] * r1[0]};
  for (int i = 0; i < 3; ++i) x[i] = (s0 * c0[i] + s1 * c1[i] + s2 * c2[i]) / det;
  return true;
}

// How far x is outside a half-space (<= 0 inside), beyond round-off.
double violation_of(const HalfSpace& h, const Vector3& x) {
  const double v = h.b - dot(h.n, x);
  const double scale = 1 + std::abs(h.b) + std::sqrt(dot(h.n, h.n)) * std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2])});
  return v > 1e-12 * scale ? v : 0.0;
}

Vector3 unit(int i) {
  Vector3 e{0, 0, 0};
  e[i] = 1;
  return e;
}

}  // namespace

namespace {

double total_violation(const std::vector<const HalfSpace*>& set, const Vector3& x) {
  double v = 0;
  for (const HalfSpace* h : set) v += std::max(0.0, violation_of(*h, x));
  return v;
}

// The least vertex of min g . d over the box and the half-spaces `set`
// (pointers into a caller's list): true with it in d when one satisfies
// every half-space of the set, else false with d the vertex of least total
// violation of the set.
bool best_vertex(const Vector3& g, const std::vector<const HalfSpace*>& set, const Vector3& lo, const Vector3& hi,
                 Vector3& d) {
  const double inf = std::numeric_limits<double>::infinity();
  bool found = false;
  double best_objective = inf, best_violation = inf;
  auto consider = [&](Vector3 x) {
    for (int i = 0; i < 3; ++i) {
      const double slack = 1e-12 * (1 + std::abs(lo[i]) + std::abs(hi[i]));
      if (!(x[i] >= lo[i] - slack && x[i] <= hi[i] + slack)) return;
      x[i] = std::clamp(x[i], lo[i], hi[i]);
    }
    const double objective = dot(g, x);
    if (found && objective >= best_objective) return;
    const double violation = total_violation(set, x);
    if (violation == 0) {
      found = true;
      best_objective = objective;
      d = x;
    } else if (!found && violation < best_violation) {
      best_violation = violation;
      d = x;
    }
  };
  // q = 0: the box's own optimum.
  Vector3 corner;
  for (int i = 0; i < 3; ++i) corner[i] = g[i] > 0 ? lo[i] : (g[i] < 0 ? hi[i] : std::clamp(0.0, lo[i], hi[i]));
  d = corner;
  consider(corner);
  if (found) return true;
  const std::size_t k = set.size();
  // q = 1: one plane, two coordinates at bounds, the third from the plane.
  for (const HalfSpace* h : set) {
    for (int j = 0; j < 3; ++j) {
      if (h->n[j] == 0) continue;
      const int a = (j + 1) % 3, b = (j + 2) % 3;
      for (int s = 0; s < 4; ++s) {
        Vector3 x;
        x[a] = (s & 1) ? hi[a] : lo[a];
        x[b] = (s & 2) ? hi[b] : lo[b];
        x[j] = (h->b - h->n[a] * x[a] - h->n[b] * x[b]) / h->n[j];
        consider(x);
      }
    }
  }
  // q = 2: two planes and one coordinate at a bound.
  for (std::size_t p = 0; p < k; ++p) {
    for (std::size_t q = p + 1; q < k; ++q) {
      for (int i = 0; i < 3; ++i) {
        for (const double bound : {lo[i], hi[i]}) {
          Vector3 x;
          if (meet(set[p]->n, set[q]->n, unit(i), set[p]->b, set[q]->b, bound, x)) consider(x);
        }
      }
    }
  }
  // q = 3: three planes.
  for (std::size_t p = 0; p < k; ++p) {
    for (std::size_t q = p + 1; q < k; ++q) {
      for (std::size_t r = q + 1; r < k; ++r) {
        Vector3 x;
        if (meet(set[p]->n, set[q]->n, set[r]->n, set[p]->b, set[q]->b, set[r]->b, x)) consider(x);
      }
    }
  }
  return found;
}

}  // namespace

bool solve_box_lp(const Vector3& g, const std::vector<HalfSpace>& half_spaces, const Vector3& lo, const Vector3& hi,
                  Vector3& d) {
  // Cutting planes: the optimum over the box and a growing set of the
  // half-spaces, each time with the one its optimum violates most, until
  // it violates none (then it is the optimum over them all, the others
  // being a relaxation's); at most three of them are active at the end, so
  // the set stays small.
  thread_local std::vector<const HalfSpace*> set;  // kept between calls: no allocation per step
  set.clear();
  for (std::size_t round = 0; round <= half_spaces.size(); ++round) {
    if (!best_vertex(g, set, lo, hi, d)) break;  // the set alone allows nothing: so do they all
    const HalfSpace* worst = nullptr;
    double most = 0;
    for (const auto& h : half_spaces) {
      const double v = violation_of(h, d);
      if (v > most) {
        most = v;
        worst = &h;
      }
    }
    if (!worst) return true;
    if (std::find(set.begin(), set.end(), worst) != set.end()) return true;  // within round-off of its own plane
    set.push_back(worst);
  }
  // No point satisfies them all: the vertex of least total violation of
  // all, among them every corner of the box (the least violation of a
  // single plane is at one).
  set.clear();
  for (const auto& h : half_spaces) set.push_back(&h);
  best_vertex(g, set, lo, hi, d);
  double least = total_violation(set, d);
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3 x{(corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1], (corner & 4) ? hi[2] : lo[2]};
    const double v = total_violation(set, x);
    if (v < least) {
      least = v;
      d = x;
    }
  }
  return false;
}

TrustRegionResult minimise_trust_region(const TrustRegionProblem& p, const Vector3& u0, const TrustRegionOptions& o) {
  TrustRegionResult r;
  auto inside = [](Vector3 x) {
    for (double& v : x) v = std::clamp(v, 0.0, 1.0);
    return x;
  };
  Vector3 u = inside(u0);
  r.u = u;
  thread_local std::vector<double> c, cd, ct, grad, shift;  // kept between calls: no allocation per search
  thread_local std::vector<HalfSpace> half_spaces;
  thread_local std::vector<std::size_t> which;  // the constraint of each nonlinear half-space
  auto evaluate = [&](const Vector3& x, bool derivative, std::vector<double>& out) {
    r.evaluations++;
    return p.constraints(x.data(), derivative, out);
  };
  if (!evaluate(u, false, c)) return r;
  const std::size_t m = c.size();
  auto linear_violation = [&](const Vector3& x) {
    double v = 0;
    for (const auto& h : p.linear) v += std::max(0.0, h.b - dot(h.n, x));
    return v;
  };
  auto violation = [&](const std::vector<double>& cc, const Vector3& x) {
    double v = 0;
    for (const double ci : cc) v += std::max(0.0, -ci);
    return v + 10 * linear_violation(x);
  };
  auto feasible = [&](const std::vector<double>& cc, const Vector3& x) {
    return std::all_of(cc.begin(), cc.end(), [](double ci) { return ci >= 0; }) && linear_violation(x) <= 1e-12;
  };
  const double f_start = p.objective(u.data());
  const double scale = std::isfinite(f_start) && std::abs(f_start) > 0 ? std::abs(f_start) : 1.0;
  auto objective = [&](const Vector3& x) { return p.objective(x.data()) / scale; };
  double f = objective(u), phi = f + o.penalty * violation(c, u);
  double best = std::numeric_limits<double>::infinity();
  Vector3 best_u = u;
  if (feasible(c, u)) {
    best = f;
    r.feasible = true;
  }
  double radius = o.initial_radius;
  grad.resize(3 * m);
  shift.assign(m, 0.0);
  double last_step = 1;
  Vector3 grad_f{};
  bool fresh = false;  // grad and grad_f are those at u
  while (r.evaluations + (fresh ? 1 : 4) <= o.max_evaluations) {
    if (!fresh) {
      for (int i = 0; i < 3; ++i) {
        Vector3 x = u;
        const double h = x[i] + o.difference_step <= 1 ? o.difference_step : -o.difference_step;
        x[i] += h;
        if (!evaluate(x, true, cd) || cd.size() != m) {
          r.u = r.feasible ? best_u : u;
          return r;
        }
        for (std::size_t j = 0; j < m; ++j) grad[3 * j + i] = (cd[j] - c[j]) / h;
        grad_f[i] = (objective(x) - f) / h;
      }
      fresh = true;
    }
    Vector3 lo, hi;
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::max(-radius, -u[i]);
      hi[i] = std::min(radius, 1 - u[i]);
    }
    // The constraints that could fall to the margin within the radius.
    half_spaces.clear();
    which.clear();
    for (std::size_t j = 0; j < m; ++j) {
      const Vector3 n{grad[3 * j], grad[3 * j + 1], grad[3 * j + 2]};
      if (!std::isfinite(c[j]) || !std::isfinite(dot(n, n))) continue;
      const double reach = (std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2])) * radius;
      // What the model missed along the last step, for a step of this radius.
      const double ahead = shift[j] * std::min(4.0, (radius / last_step) * (radius / last_step));
      if (c[j] - reach < o.margin + ahead) {
        half_spaces.push_back({n, o.margin + ahead - c[j]});
        which.push_back(j);
      }
    }
    for (const auto& h : p.linear) half_spaces.push_back({h.n, h.b - dot(h.n, u)});
    Vector3 d{0, 0, 0};
    solve_box_lp(grad_f, half_spaces, lo, hi, d);
    // The merit the linear models predict at u + d.
    double model_violation = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double cj = c[j] + grad[3 * j] * d[0] + grad[3 * j + 1] * d[1] + grad[3 * j + 2] * d[2];
      if (std::isfinite(cj)) model_violation += std::max(0.0, -cj);
    }
    Vector3 ud;
    for (int i = 0; i < 3; ++i) ud[i] = u[i] + d[i];
    model_violation += 10 * linear_violation(ud);
    const double predicted = phi - (f + dot(grad_f, d) + o.penalty * model_violation);
    const double step = std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
    if (!(predicted > 1e-12 * (1 + std::abs(phi))) || step < 1e-15) {
      // Nothing to gain within this radius by the models: a smaller one.
      if (radius <= o.tolerance) break;
      radius *= 0.25;
      continue;
    }
    const Vector3 trial = inside(ud);
    if (!evaluate(trial, false, ct) || ct.size() != m) {
      radius = 0.5 * std::min(radius, step);
      if (radius < o.tolerance) break;
      continue;
    }
    const double ft = objective(trial), phit = ft + o.penalty * violation(ct, trial);
    const double ratio = (phi - phit) / predicted;
    const Vector3 taken = trial;
    if (ratio > 0.1) {
      // Each constraint's curvature along this step: how much its model
      // over-predicted it, kept as a shift of its plane for the next steps.
      for (std::size_t j = 0; j < m; ++j) {
        const double model = c[j] + grad[3 * j] * d[0] + grad[3 * j + 1] * d[1] + grad[3 * j + 2] * d[2];
        shift[j] = std::isfinite(model) && std::isfinite(ct[j]) ? std::max(0.0, model - ct[j]) : 0.0;
      }
      last_step = step;
      u = taken;
      c.swap(ct);
      f = ft;
      phi = phit;
      fresh = false;
      const bool ok = feasible(c, u);
      if (ok && f < best) {
        best = f;
        best_u = u;
        r.feasible = true;
      }
      if (ratio > 0.75 && step > 0.99 * radius) radius = std::min(2 * radius, o.max_radius);
      if (ok && step < o.tolerance) break;
    } else {
      radius = 0.5 * std::min(radius, step);
      if (radius < o.tolerance) break;
    }
  }
  r.u = r.feasible ? best_u : u;
  return r;
}

}  // namespace flexmdo::panel
