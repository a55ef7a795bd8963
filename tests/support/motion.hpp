// Test support: a state moving along its velocity for a short time h (for central finite
// differences along the motion), and small helpers shared by the independent-route tests.
#pragma once

#include "evaluate.hpp"
#include "spart/spart.hpp"

#include <Eigen/Geometry>

#include <string>

namespace spart::test {

using Data = KinematicsData<double, Dynamic, Dynamic>;

struct Motion {
  const ModelXd& model;
  State s;

  /// Configuration and velocity after time h along the motion (u0 angular part in the body frame).
  void at(double h, Data& d) const {
    const Eigen::Vector3d w = s.u0.head<3>() * h;
    Eigen::Matrix3d R0 = s.R0;
    if (w.norm() > 0) R0 = s.R0 * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    const Eigen::Vector3d r0 = s.r0 + h * s.u0.tail<3>();
    const Eigen::VectorXd q = s.qm + h * s.um;
    const Vector6<double> u0 = s.u0 + h * s.u0dot;
    const Eigen::VectorXd um = s.um + h * s.umdot;
    update_kinematics(model, d, R0, r0, q, u0, um);
  }
  /// Everything at h = 0, including twist rates.
  Data now() const {
    Data d(model);
    at(0.0, d);
    accelerations(model, d, s.u0dot, s.umdot);
    return d;
  }
  Eigen::VectorXd qdot() const {
    Eigen::VectorXd u(6 + s.um.size());
    u << s.u0, s.um;
    return u;
  }
  Eigen::VectorXd qddot() const {
    Eigen::VectorXd u(6 + s.um.size());
    u << s.u0dot, s.umdot;
    return u;
  }
};

/// The largest |entry| of a (0 for an empty matrix).
inline double max_abs(const Eigen::MatrixXd& a) { return a.size() == 0 ? 0.0 : a.cwiseAbs().maxCoeff(); }

/// The plant's state of s (attitude R0 as a quaternion, r0, qm, u0, um), at fixed or runtime size.
template <int N = Dynamic>
FloatingBaseState<double, N> plant_state(const State& s) {
  FloatingBaseState<double, N> x;
  if constexpr (N == Dynamic) x = FloatingBaseState<double, N>(static_cast<int>(s.qm.size()));
  x.base_attitude = Eigen::Quaterniond(s.R0);
  x.base_position = s.r0;
  x.joint_positions = s.qm;
  x.base_velocity = s.u0;
  x.joint_rates = s.um;
  return x;
}

/// The plant's forces of s: tau0, taum and the external wrenches wF0, wFm (inertial frame).
template <int N, int NB>
GeneralizedForces<double, N, NB> plant_forces(const Model<double, N, NB>& model, const State& s) {
  GeneralizedForces<double, N, NB> f(model);
  f.base = s.tau0;
  f.joints = s.taum;
  f.base_wrench = s.wF0;
  f.link_wrenches = s.wFm;
  return f;
}

inline Eigen::VectorXd stacked(const Array<Vector6<double>, Dynamic>& v) {
  Eigen::VectorXd out(6 * static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out.segment<6>(6 * static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Block-diagonal M = diag(M_0, ..., M_n) (Eq. 30, 35) and SPART's Mdot = diag(omega x I, 0) (Eq. 32).
inline Eigen::MatrixXd block_inertia(const ModelXd& model, const Data& d) {
  const int nb = model.num_bodies();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6 * nb, 6 * nb);
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    M.block<3, 3>(6 * i, 6 * i) = d.inertia[k];
    M.block<3, 3>(6 * i + 3, 6 * i + 3) = model.bodies()[k].mass * Eigen::Matrix3d::Identity();
  }
  return M;
}
inline Eigen::MatrixXd block_inertia_rate(const ModelXd& model, const Data& d) {
  const int nb = model.num_bodies();
  Eigen::MatrixXd Md = Eigen::MatrixXd::Zero(6 * nb, 6 * nb);
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Md.block<3, 3>(6 * i, 6 * i) = skew(d.twist[k].head<3>()) * d.inertia[k];
  }
  return Md;
}

}  // namespace spart::test
