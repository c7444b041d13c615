#include "core/demo/rigid_fit.h"

#include <Eigen/SVD>
#include <cmath>

namespace synergos::demo {

RigidFit FitRigid(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& current) {
  RigidFit fit;
  const Eigen::Index n = reference.cols();
  if (n < 3 || current.cols() != n) return fit;
  const Eigen::Vector3d c_ref = reference.rowwise().mean();
  const Eigen::Vector3d c_cur = current.rowwise().mean();
  const Eigen::Matrix3Xd a = reference.colwise() - c_ref;
  const Eigen::Matrix3Xd b = current.colwise() - c_cur;
  const Eigen::Matrix3d h = a * b.transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Collinear markers leave the rotation about their line undetermined.
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(1) > 1e-9 * std::max(1.0, s(0)))) return fit;
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // NOTE: the sign correction keeps a proper rotation when the best orthogonal fit is a reflection.
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  fit.transform.linear() = r;
  fit.transform.translation() = c_cur - r * c_ref;
  fit.rms_residual = std::sqrt(
      ((r * reference).colwise() + fit.transform.translation() - current).colwise().squaredNorm().mean());
  fit.ok = true;
  return fit;
}

}  // namespace synergos::demo
