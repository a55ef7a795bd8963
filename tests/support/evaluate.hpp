// Test support: every kinematic quantity of one state, in SPART's layout (as in the
// reference files' `outputs`), for any model type.
#pragma once

#include "spart/spart.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace spart::test {

struct State {
  Eigen::Matrix3d R0;
  Eigen::Vector3d r0;
  Eigen::VectorXd qm, um, umdot;
  Vector6<double> u0, u0dot;
};

/// Outputs keyed by SPART name; 3-D arrays (RJ, RL, Im) as a list of matrices.
struct Outputs {
  std::map<std::string, Eigen::MatrixXd> mat;
  std::map<std::string, std::vector<Eigen::MatrixXd>> stacks;
};

template <class Model>
Outputs evaluate_kinematics(const Model& model, const State& s) {
  using Scalar = typename Model::Scalar;
  constexpr int N = Model::N, NB = Model::NB;
  KinematicsData<Scalar, N, NB> data(model);
  const Matrix3<Scalar> R0 = s.R0.cast<Scalar>();
  const Vector3<Scalar> r0 = s.r0.cast<Scalar>();
  const VectorN<Scalar, N> qm = s.qm.cast<Scalar>(), um = s.um.cast<Scalar>(), umdot = s.umdot.cast<Scalar>();
  const Vector6<Scalar> u0 = s.u0.cast<Scalar>(), u0dot = s.u0dot.cast<Scalar>();
  forward_kinematics(model, R0, r0, qm, data);
  link_inertias(model, data);
  velocities(model, data, u0, um);
  accelerations(model, data, um, u0dot, umdot);

  const int n = model.num_links(), nq = model.num_coordinates();
  Outputs o;
  auto& m = o.mat;
  for (const char* k : {"rJ", "rL", "e", "g"}) m[k] = Eigen::MatrixXd::Zero(3, n);
  m["tL"] = Eigen::MatrixXd::Zero(6, n);
  m["tLdot"] = Eigen::MatrixXd::Zero(6, n);
  m["pm"] = Eigen::MatrixXd::Zero(6, n);
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    o.stacks["RJ"].push_back(data.R_joint[k].template cast<double>());
    o.stacks["RL"].push_back(data.R[k].template cast<double>());
    o.stacks["Im"].push_back(data.inertia[k].template cast<double>());
    m["rJ"].col(i - 1) = data.r_joint[k].template cast<double>();
    m["rL"].col(i - 1) = data.r[k].template cast<double>();
    m["e"].col(i - 1) = data.axis[k].template cast<double>();
    m["g"].col(i - 1) = data.joint_to_com[k].template cast<double>();
    m["tL"].col(i - 1) = data.twist[k].template cast<double>();
    m["tLdot"].col(i - 1) = data.twist_rate[k].template cast<double>();
    m["pm"].col(i - 1) = joint_twist_vector(model, data, i).template cast<double>();
  }
  m["t0"] = data.twist[0].template cast<double>();
  m["t0dot"] = data.twist_rate[0].template cast<double>();
  m["I0"] = data.inertia[0].template cast<double>();
  m["P0"] = base_twist_matrix(data).template cast<double>();
  m["r_com"] = center_of_mass(model, data).template cast<double>();

  Matrix6<Scalar> J0 = Matrix6<Scalar>::Zero(), J0dot = Matrix6<Scalar>::Zero();
  Matrix6N<Scalar, N> Jm = Matrix6N<Scalar, N>::Zero(6, nq), Jmdot = Matrix6N<Scalar, N>::Zero(6, nq);
  jacobian(model, data, n, data.r[static_cast<std::size_t>(n)], J0, Jm);
  jacobian_derivative(model, data, n, data.r[static_cast<std::size_t>(n)], J0dot, Jmdot);
  m["J0"] = J0.template cast<double>();
  m["Jm"] = Jm.template cast<double>();
  m["J0dot"] = J0dot.template cast<double>();
  m["Jmdot"] = Jmdot.template cast<double>();
  NocMatrix<Scalar, N, NB> Nm(6 + 6 * n, 6 + nq), Nd(6 + 6 * n, 6 + nq);
  natural_orthogonal_complement(model, data, Nm);
  natural_orthogonal_complement_derivative(model, data, Nd);
  m["N"] = Nm.template cast<double>();
  m["Ndot"] = Nd.template cast<double>();
  return o;
}

}  // namespace spart::test
