#include "flexmdo/util/matrix_market.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace flexmdo {

void write_matrix_market(const std::string& path, const Eigen::MatrixXd& m, const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "%%MatrixMarket matrix array real general\n";
  if (!comment.empty()) out << "% " << comment << "\n";
  out << m.rows() << " " << m.cols() << "\n" << std::setprecision(17);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) out << m(i, j) << "\n";
  if (!out) throw std::runtime_error("writing " + path + " failed");
}

Eigen::MatrixXd read_matrix_market(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string header;
  std::getline(in, header);
  const bool array = header.find("array") != std::string::npos;
  const bool symmetric = header.find("symmetric") != std::string::npos;
  std::string line;
  while (std::getline(in, line) && !line.empty() && line[0] == '%') {
  }
  std::istringstream dims(line);
  Eigen::Index rows = 0, cols = 0, entries = 0;
  dims >> rows >> cols;
  if (!array) dims >> entries;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  if (array) {
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) in >> m(i, j);
  } else {
    for (Eigen::Index k = 0; k < entries; ++k) {
      Eigen::Index i, j;
      double v;
      in >> i >> j >> v;
      m(i - 1, j - 1) = v;
      if (symmetric) m(j - 1, i - 1) = v;
    }
  }
  if (!in) throw std::runtime_error(path + ": truncated Matrix Market file");
  return m;
}

}  // namespace flexmdo
