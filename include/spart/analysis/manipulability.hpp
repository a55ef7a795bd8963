// spart/analysis/manipulability.hpp - kinematic, static and dynamic manipulability ellipsoids
// of a point on the arm, fixed or floating base (SPART paper Sec. 4.2, Eq. 50-51).
#pragma once

#include "spart/control/floating_base_jacobian.hpp"
#include "spart/dynamics/generalized_inertia.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <cmath>

namespace spart {

/// An ellipsoid x^T A^-1 x = 1 in the selected task rows (dimension m <= 6; storage is fixed,
/// 6 x 6 at most, so nothing allocates): principal directions (columns of `axes`, in the
/// task-row order) and semi-axes (descending), and the measure of the ellipsoid (the product
/// of the semi-axes, proportional to its volume).
template <class Scalar>
struct Ellipsoid {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>;
  int dimension = 0;
  Matrix axes;
  Vector semi_axes;
  Scalar measure = 0;
};

template <class Scalar>
struct ManipulabilityOptions {
  /// Body carrying the point, and the point in that body's CoM frame.
  int body = 0;
  Vector3<Scalar> point = Vector3<Scalar>::Zero();
  /// Rows of the point's twist [omega; v] (inertial) the ellipsoid lives in (1 = kept),
  /// e.g. 0 0 0 1 1 0 for planar x, y.
  Vector6<Scalar> rows = (Vector6<Scalar>() << 0, 0, 0, 1, 1, 1).finished();
  /// Floating base (zero momentum, the base reacts: J* and the reduced inertia) or base held.
  bool floating_base = false;
};

/// Manipulability of a point, with J = S Jm (base held) or S J* (floating, zero momentum) over
/// the selected rows S, and M the joint-space inertia seen by the joints (Hm, or for the
/// floating base H* = Hm - H0m^T H0^-1 H0m):
///  - kinematic (Eq. 50-51): twists of unit-norm joint rates, t^T (J J^T)^-1 t = 1;
///    semi-axes sqrt(eig(J J^T)), measure km = sqrt(det(J J^T));
///  - static: forces balanced by unit-norm joint torques (tau = J^T F), F^T (J J^T) F = 1;
///    the same axes, semi-axes 1 / sqrt(eig(J J^T)), measure 1 / km;
///  - dynamic (Yoshikawa 1985; Umetsu & Yoshida for the floating base): accelerations of
///    unit-norm joint torques from rest, a = J M^-1 tau, a^T (J M^-2 J^T)^-1 a = 1;
///    semi-axes sqrt(eig(J M^-2 J^T)).
/// Each call needs update_kinematics (poses; the rates are not used). Computed from the SVD of
/// J (or J M^-1). At a singular pose the kinematic measure is 0 to round-off (eps |J|) and the
/// static semi-axes along the lost directions are huge or infinite. More rows than joints:
/// the semi-axes beyond rank n are 0 and the measure is 0. Built once from the model (a Dynamic model allocates here); calls allocate
/// nothing and return a reference valid until the next call.
template <class Scalar, int N, int NB = N>
class Manipulability {
 public:
  using Options = ManipulabilityOptions<Scalar>;

  Manipulability(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options), map_(model), M_llt_(model.num_coordinates()),
        svd_(selected_rows(options), selected_rows(options), Eigen::ComputeFullU) {
    const int nq = model.num_coordinates(), m = selected_rows(options);
    J_.setZero(m, nq);
    JMinv_.setZero(m, nq);
    MinvJt_.setZero(nq, m);
    work_.setZero(nq, m);
    house_.setZero(nq);
    square_.setZero(m, m);
    H0m_.setZero(6, nq);
    Hm_.setZero(nq, nq);
    result_.dimension = m;
    result_.axes.setZero(m, m);
    result_.semi_axes.setZero(m);
  }

  /// Number of selected rows.
  int dimension() const noexcept { return result_.dimension; }

  const Ellipsoid<Scalar>& kinematic(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                     DynamicsData<Scalar, N, NB>& dyn) noexcept {
    jacobian_rows(model, kin, dyn);
    return decompose(J_, false);
  }

  const Ellipsoid<Scalar>& static_force(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                        DynamicsData<Scalar, N, NB>& dyn) noexcept {
    jacobian_rows(model, kin, dyn);
    return decompose(J_, true);
  }

  const Ellipsoid<Scalar>& dynamic(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                   DynamicsData<Scalar, N, NB>& dyn) noexcept {
    jacobian_rows(model, kin, dyn);
    generalized_inertia(model, kin, dyn, H0_, H0m_, Hm_);
    if (options_.floating_base)  // H* = Hm - H0m^T H0^-1 H0m (H0^-1 H0m: jacobian_rows' map has it)
      Hm_.noalias() -= map_.H0m().transpose() * map_.base_response();
    M_llt_.compute(Hm_);
    MinvJt_ = J_.transpose();  // M^-1 J^T; J M^-1 = (M^-1 J^T)^T, M symmetric
    detail::solve_in_place_by_columns(M_llt_, MinvJt_);
    JMinv_ = MinvJt_.transpose();
    return decompose(JMinv_, false);
  }

 private:
  using JointMatrix = Eigen::Matrix<Scalar, N, N>;
  using RowsJacobian = Eigen::Matrix<Scalar, Eigen::Dynamic, N, 0, 6, N>;
  using JointsByRows = Eigen::Matrix<Scalar, N, Eigen::Dynamic, 0, N, 6>;

  static int selected_rows(const Options& o) noexcept {
    int m = 0;
    for (int i = 0; i < 6; ++i) m += o.rows(i) != Scalar(0) ? 1 : 0;
    return m;
  }

  void jacobian_rows(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                     DynamicsData<Scalar, N, NB>& dyn) noexcept {
    const auto k = static_cast<std::size_t>(options_.body);
    map_.update(model, kin, dyn, options_.body, kin.r[k] + kin.R[k] * options_.point);
    const auto& full = options_.floating_base ? map_.generalized() : map_.Jm();
    int row = 0;
    for (int i = 0; i < 6; ++i)
      if (options_.rows(i) != Scalar(0)) J_.row(row++) = full.row(i);
  }

  /// Ellipsoid B B^T from the SVD B = U diag(s) V^T: axes U, semi-axes s (descending; zero
  /// beyond rank n when there are more rows than joints), measure prod(s) = sqrt(det(B B^T)).
  /// inverse: the ellipsoid (B B^T)^-1, semi-axes 1/s, measure 1/prod(s). The singular values
  /// of B itself, not the eigenvalues of B B^T, so small semi-axes keep their accuracy (eps |B|,
  /// not sqrt(eps) |B|). B is m x n with m <= 6: for m <= n, a Householder QR B^T = Q R (written
  /// out so that no Eigen temporary is sized at run time) leaves B = R^T Q^T and the SVD of the
  /// m x m R^T has B's U and s; for m > n, B padded with zero columns is square.
  const Ellipsoid<Scalar>& decompose(const RowsJacobian& B, bool inverse) noexcept {
    using std::abs;
    using std::sqrt;
    const int m = result_.dimension, n = static_cast<int>(B.cols());
    square_.setZero();
    if (m <= n) {
      work_ = B.transpose();  // n x m
      for (int k = 0; k < m; ++k) {
        Scalar norm2 = 0;
        for (int i = k; i < n; ++i) norm2 += work_(i, k) * work_(i, k);
        const Scalar norm = sqrt(norm2);
        if (norm == Scalar(0)) continue;
        const Scalar alpha = work_(k, k) > Scalar(0) ? -norm : norm;
        // v = x - alpha e_k, reflector 1 - 2 v v^T / (v^T v); v^T v = 2 norm (norm + |x_k|)
        for (int i = k; i < n; ++i) house_(i) = work_(i, k);
        house_(k) -= alpha;
        const Scalar vtv = Scalar(2) * norm * (norm + abs(work_(k, k)));
        for (int j = k; j < m; ++j) {
          Scalar dot = 0;
          for (int i = k; i < n; ++i) dot += house_(i) * work_(i, j);
          const Scalar f = Scalar(2) * dot / vtv;
          for (int i = k; i < n; ++i) work_(i, j) -= f * house_(i);
        }
      }
      for (int i = 0; i < m; ++i)
        for (int j = i; j < m; ++j) square_(j, i) = work_(i, j);  // R^T
    } else {
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) square_(i, j) = B(i, j);
    }
    svd_.compute(square_);
    const auto& sv = svd_.singularValues();
    Scalar measure = Scalar(1);
    for (int i = 0; i < m; ++i) {
      const int j = inverse ? m - 1 - i : i;  // static: the largest semi-axis is 1/smallest s
      result_.semi_axes(i) = inverse ? Scalar(1) / sv(j) : sv(j);
      result_.axes.col(i) = svd_.matrixU().col(j);
      measure *= sv(i);
    }
    result_.measure = inverse ? Scalar(1) / measure : measure;
    return result_;
  }

  Options options_;
  FloatingBaseJacobian<Scalar, N, NB> map_;
  RowsJacobian J_, JMinv_;
  JointsByRows MinvJt_;
  Matrix6<Scalar> H0_;
  Matrix6N<Scalar, N> H0m_;
  JointMatrix Hm_;
  Eigen::LLT<JointMatrix> M_llt_;
  JointsByRows work_;
  VectorN<Scalar, N> house_;
  typename Ellipsoid<Scalar>::Matrix square_;
  Eigen::JacobiSVD<typename Ellipsoid<Scalar>::Matrix, Eigen::NoQRPreconditioner> svd_;
  Ellipsoid<Scalar> result_;
};

}  // namespace spart
