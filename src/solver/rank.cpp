// The numerical rank of a Jacobian (rank.hpp).

#include "rank.hpp"

#include <Eigen/SVD>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/binary128.hpp"

namespace kirchhoff::solver_detail {

template <class T>
int numerical_rank(const MatrixT<T>& J, double threshold) {
  Eigen::MatrixXd Jd(J.rows(), J.cols());
  for (int i = 0; i < J.rows(); ++i)
    for (int j = 0; j < J.cols(); ++j) Jd(i, j) = to_double(J(i, j));
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > threshold * sv[0]) ++rank;
  return rank;
}

#define KIRCHHOFF_INSTANTIATE(T) template int numerical_rank<T>(const MatrixT<T>&, double);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace kirchhoff::solver_detail
