#pragma once
// Continuous-time algebraic Riccati equation and the LQR gain.
// Eigen has no CARE solver: this one uses the matrix sign function of the
// Hamiltonian (Newton iteration with determinant scaling; Roberts 1971,
// Byers 1987), then solves for X from the stable invariant subspace.
#include <Eigen/Dense>

#include <string>

namespace flexmdo::loads {

struct CareOptions {
  int max_iterations = 100;     ///< sign-function Newton steps, >= 1
  double tolerance = 1e-12;     ///< relative change of the iterate that ends it, > 0
};

struct CareResult {
  bool converged = false;
  int iterations = 0;
  Eigen::MatrixXd x;            ///< stabilizing solution, symmetric
  double residual = 0;          ///< ||A'X + XA - XBR^-1B'X + Q||_F / ||Q||_F
  std::string message;
};

/// Solves A'X + XA - X B R^-1 B' X + Q = 0 for the stabilizing X.
/// Q symmetric positive semi-definite, R symmetric positive definite.
CareResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const CareOptions& options = {});

/// LQR gain K = R^-1 B' X, for u = -K x.
Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& r, CareResult* care = nullptr);

}  // namespace flexmdo::loads
