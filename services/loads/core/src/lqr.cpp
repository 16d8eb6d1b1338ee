#include "flexmdo/loads/lqr.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>

namespace flexmdo::loads {

CareResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const CareOptions& options) {
  const int n = static_cast<int>(a.rows());
  if (a.cols() != n || b.rows() != n || q.rows() != n || q.cols() != n || r.rows() != b.cols() ||
      r.cols() != b.cols()) {
    throw InvalidInput("solve_care: inconsistent sizes (A " + std::to_string(a.rows()) + "x" +
                       std::to_string(a.cols()) + ", B " + std::to_string(b.rows()) + "x" +
                       std::to_string(b.cols()) + ")");
  }
  CareResult out;
  const Eigen::MatrixXd g = b * r.ldlt().solve(b.transpose());
  Eigen::MatrixXd z(2 * n, 2 * n);
  z << a, -g, -q, -a.transpose();
  for (out.iterations = 1; out.iterations <= options.max_iterations; ++out.iterations) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const Eigen::MatrixXd zinv = lu.inverse();
    // Determinant scaling |det Z|^(1/2n), from the LU diagonal (log to avoid overflow).
    double log_det = 0;
    const Eigen::MatrixXd& lu_m = lu.matrixLU();
    for (int i = 0; i < 2 * n; ++i) log_det += std::log(std::abs(lu_m(i, i)));
    const double c = std::exp(log_det / (2.0 * n));
    const Eigen::MatrixXd next = 0.5 * (z / c + c * zinv);
    const double change = (next - z).lpNorm<1>() / std::max(1e-300, next.lpNorm<1>());
    z = next;
    if (!std::isfinite(change)) break;
    if (change < options.tolerance) {
      out.converged = true;
      break;
    }
  }
  // Stable subspace: [W12; W22 + I] X = -[W11 + I; W21].
  const Eigen::MatrixXd i = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + i;
  rhs << z.topLeftCorner(n, n) + i, z.bottomLeftCorner(n, n);
  out.x = -lhs.colPivHouseholderQr().solve(rhs);
  out.x = 0.5 * (out.x + out.x.transpose());
  const Eigen::MatrixXd res = a.transpose() * out.x + out.x * a - out.x * g * out.x + q;
  out.residual = res.norm() / std::max(1e-300, q.norm());
  if (!out.converged) {
    out.message = "matrix sign iteration did not converge in " + std::to_string(options.max_iterations) +
                  " steps: the pair (A, B) may not be stabilizable or (A, Q) not detectable";
  }
  return out;
}

Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& r, CareResult* care) {
  CareResult c = solve_care(a, b, q, r);
  const Eigen::MatrixXd k = r.ldlt().solve(b.transpose() * c.x);
  if (care != nullptr) *care = std::move(c);
  return k;
}

}  // namespace flexmdo::loads
