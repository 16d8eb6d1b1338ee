#pragma once
// Dense matrices in Matrix Market "array" format (column-major), readable by
// scipy.io.mmread, MATLAB/Octave mmread and Julia MatrixMarket.
#include <Eigen/Dense>

#include <string>

namespace flexmdo {

/// Writes `m` to `path`; throws std::runtime_error naming the path on failure.
void write_matrix_market(const std::string& path, const Eigen::MatrixXd& m, const std::string& comment = "");
/// Reads a dense ("array") or coordinate ("coordinate real general/symmetric") file.
Eigen::MatrixXd read_matrix_market(const std::string& path);

}  // namespace flexmdo
